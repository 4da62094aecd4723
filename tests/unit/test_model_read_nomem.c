/* test_model_read_nomem.c -- out of memory while reading a model file is an
 * error, never the end of the file.
 *
 * The reader grows its buffer by doubling.  With the address space limited
 * (setrlimit RLIMIT_AS) to what the program uses plus 100 MB, a 72 MB file
 * fits its 64 MB buffer but not the 128 MB one.  The file is a valid model
 * followed by comment lines and, last, a statement the reader refuses: cut
 * short at 64 MB it was a valid model (the run meshed it and exited 0);
 * read whole it is refused; out of memory must say so.  Linux only (the
 * program's size from /proc/self/statm); skipped under AddressSanitizer,
 * whose shadow memory needs the address space.
 */
#define _XOPEN_SOURCE 700
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "aq_model.h"
#include "aq_test.h"

#if defined(__SANITIZE_ADDRESS__)
#define AQ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AQ_ASAN 1
#endif
#endif

static const char *const PATH = "test_model_read_nomem.aqm";
#define FILE_MB 72
#define HEADROOM_MB 100

static int write_model(void) {
  FILE *f = fopen(PATH, "wb");
  if (!f) return 0;
  fputs("aqmesh 1\npoint 1 0 0 1\npoint 2 1 0 1\npoint 3 0 1 1\ndomain D material 1\nloop 1 2 3\n", f);
  char line[1024];
  memset(line, 'x', sizeof line);
  line[0] = '#';
  line[sizeof line - 1] = '\n';
  for (long k = 0; k < FILE_MB * 1024L; k++) fwrite(line, 1, sizeof line, f);
  fputs("bogus statement\n", f);
  return fclose(f) == 0;
}

/* Address space in use now, in bytes (0 when unknown). */
static size_t address_space_now(void) {
  FILE *f = fopen("/proc/self/statm", "r");
  unsigned long pages = 0;
  if (!f) return 0;
  if (fscanf(f, "%lu", &pages) != 1) pages = 0;
  fclose(f);
  return (size_t)pages * (size_t)sysconf(_SC_PAGESIZE);
}

static void a_failed_realloc_while_reading_is_out_of_memory(void) {
  size_t now = address_space_now();
  if (!now) {
    printf("  no /proc/self/statm: skipped\n");
    return;
  }
  AQ_CHECK(write_model());
  struct rlimit old, lim;
  AQ_CHECK(getrlimit(RLIMIT_AS, &old) == 0);
  lim = old;
  lim.rlim_cur = (rlim_t)(now + (size_t)HEADROOM_MB * 1024 * 1024);
  if (old.rlim_max != RLIM_INFINITY && lim.rlim_cur > old.rlim_max) lim.rlim_cur = old.rlim_max;
  AQ_CHECK(setrlimit(RLIMIT_AS, &lim) == 0);
  aq_model *m = NULL;
  aq_diag d;
  aq_status s = aq_model_read(PATH, &m, &d);
  setrlimit(RLIMIT_AS, &old);
  AQ_CHECK_MSG(s == AQ_ERR_NOMEM && m == NULL, "status %s (%s:%d: %s), want out of memory", aq_strerror(s),
               d.file, d.line, d.msg);
  aq_model_destroy(m);
  /* with the memory it needs, the whole file is read and refused at its end */
  s = aq_model_read(PATH, &m, &d);
  AQ_CHECK_MSG(s == AQ_ERR_SYNTAX && d.line > FILE_MB * 1024, "whole file: %s:%d: %s", d.file, d.line, d.msg);
  aq_model_destroy(m);
  remove(PATH);
}

int main(void) {
#ifdef AQ_ASAN
  (void)a_failed_realloc_while_reading_is_out_of_memory; /* ASan reserves address space of its own */
  printf("test_model_read_nomem: skipped under AddressSanitizer\n");
  return 0;
#else
  a_failed_realloc_while_reading_is_out_of_memory();
  return aq_test_result("test_model_read_nomem");
#endif
}
