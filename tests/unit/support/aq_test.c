#include "aq_test.h"

#include <stdlib.h>

int aq_test_failures = 0;
int aq_test_checks = 0;

int aq_test_result(const char *name) {
  printf("%s: %d checks, %d failed\n", name, aq_test_checks, aq_test_failures);
  return aq_test_failures ? 1 : 0;
}

char *aq_test_read_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  char *s = NULL;
  long n = -1;
  if (fseek(f, 0, SEEK_END) == 0) n = ftell(f);
  if (n >= 0 && fseek(f, 0, SEEK_SET) == 0) s = malloc((size_t)n + 1);
  if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
    free(s);
    s = NULL;
  }
  if (s) s[n] = '\0';
  fclose(f);
  return s;
}
