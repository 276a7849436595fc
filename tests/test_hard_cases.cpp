// tests/test_hard_cases.cpp — placeholder
