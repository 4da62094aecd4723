/* aq_atomic.c -- files written whole or not at all (see aq_atomic.h). */
#include "aq_atomic.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

aq_status aq_atomic_open(aq_atomic *a, const char *path, aq_diag *d) {
  memset(a, 0, sizeof *a);
  a->path = path;
  size_t len = strlen(path);
  a->tmp = malloc(len + 16);
  if (!a->tmp) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory");
  memcpy(a->tmp, path, len);
  memcpy(a->tmp + len, ".tmp-XXXXXX", 12);
  int fd = mkstemp(a->tmp);
  if (fd < 0) {
    int err = errno;
    free(a->tmp);
    a->tmp = NULL;
    return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot write: %s", strerror(err));
  }
  (void)fchmod(fd, 0644); /* (mkstemp makes it 0600) */
  a->f = fdopen(fd, "wb");
  if (!a->f) {
    int err = errno;
    close(fd);
    aq_atomic_abort(a);
    return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot write: %s", strerror(err));
  }
  return AQ_OK;
}

aq_status aq_atomic_commit(aq_atomic *a, aq_diag *d) {
  int bad = 0, err = 0;
  if (a->f) {
    bad = ferror(a->f);
    err = errno;
    if (fclose(a->f) != 0 && !bad) { bad = 1; err = errno; }
    a->f = NULL;
  }
  if (!bad && rename(a->tmp, a->path) != 0) { bad = 1; err = errno; }
  if (bad) {
    aq_atomic_abort(a);
    return aq_diag_set(d, AQ_ERR_IO, a->path, 0, "cannot write: %s", strerror(err ? err : EIO));
  }
  free(a->tmp);
  a->tmp = NULL;
  return AQ_OK;
}

void aq_atomic_abort(aq_atomic *a) {
  if (a->f) fclose(a->f);
  a->f = NULL;
  if (a->tmp) {
    remove(a->tmp);
    free(a->tmp);
  }
  a->tmp = NULL;
}
