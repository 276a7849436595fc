/* master_shader/uber_kernels_archive.c — gives the ts_uber_kernels archive a source of its own; the
 * übershader objects compiled from master_shader.c are added to it by CMake. */
typedef int ts_uber_kernels_translation_unit_is_not_empty;
