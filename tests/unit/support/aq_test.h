/* aq_test.h -- tiny assertion helpers for the C unit tests.
 * A failed check prints file:line and the expression, counts a failure,
 * and the test's main() returns aq_test_result(). */
#ifndef AQ_TEST_H
#define AQ_TEST_H

#include <stdio.h>

extern int aq_test_failures;
extern int aq_test_checks;

#define AQ_CHECK(cond)                                                        \
  do {                                                                        \
    aq_test_checks++;                                                         \
    if (!(cond)) {                                                            \
      aq_test_failures++;                                                     \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                         \
  } while (0)

#define AQ_CHECK_MSG(cond, ...)                                               \
  do {                                                                        \
    aq_test_checks++;                                                         \
    if (!(cond)) {                                                            \
      aq_test_failures++;                                                     \
      fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                           \
      fprintf(stderr, "\n");                                                  \
    }                                                                         \
  } while (0)

/* Print a summary line and return the exit status for main(). */
int aq_test_result(const char *name);

/* Whole file as a NUL-terminated string (caller frees); NULL if it cannot
 * be opened or read completely. */
char *aq_test_read_file(const char *path);

#endif
