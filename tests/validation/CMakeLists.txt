# tests of this family are added here
bubbles_test(test_bubble_cases LABELS validation SOURCES test_bubble_cases.cpp DEPS bubbles_validation)
bubbles_test(test_bubble_cases_slow LABELS slow SOURCES test_bubble_cases_slow.cpp DEPS bubbles_validation)
bubbles_test(test_stress_case LABELS unit SOURCES test_stress_case.cpp DEPS bubbles_validation)
