// scene/flip_color.h — the colour spaces of FLIP (scene/flip.h): sRGB, linear RGB, XYZ, YCxCz, CIELab, Hunt, HyAB.
#pragma once

namespace tileshade::flip {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

double srgbToLinear(double c);
double linearToSrgb(double c);
Vec3 linearRgbToXyz(Vec3 rgb);
Vec3 xyzToLinearRgb(Vec3 xyz);
/// YCxCz (the opponent space of the CSF filtering), relative to the D65 white XYZ(1, 1, 1 linear).
Vec3 xyzToYcxcz(Vec3 xyz);
Vec3 ycxczToXyz(Vec3 ycxcz);
Vec3 xyzToLab(Vec3 xyz);
/// Hunt adjustment: (L, 0.01 L a, 0.01 L b).
Vec3 huntAdjust(Vec3 lab);
/// HyAB distance: |dL| + ||(da, db)||.
double hyab(Vec3 a, Vec3 b);
/// The largest colour difference: HyAB of Hunt-adjusted Lab of linear green (0,1,0) and blue (0,0,1).
double hyabMaxGreenBlue();

}  // namespace tileshade::flip
