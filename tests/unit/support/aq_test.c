#include "aq_test.h"

int aq_test_failures = 0;
int aq_test_checks = 0;

int aq_test_result(const char *name) {
  printf("%s: %d checks, %d failed\n", name, aq_test_checks, aq_test_failures);
  return aq_test_failures ? 1 : 0;
}
