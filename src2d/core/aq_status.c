/* aq_status.c -- status strings and diagnostics. */
#include "aq_status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *aq_strerror(aq_status s) {
  switch (s) {
  case AQ_OK: return "success";
  case AQ_ERR_NOMEM: return "out of memory";
  case AQ_ERR_IO: return "input/output error";
  case AQ_ERR_SYNTAX: return "syntax error in model file";
  case AQ_ERR_MODEL: return "invalid model";
  case AQ_ERR_GEOMETRY: return "invalid geometry";
  case AQ_ERR_MESH: return "triangle meshing failed";
  case AQ_ERR_QUAD: return "quadrilateral conversion failed";
  case AQ_ERR_LAYERS: return "invalid layer stack";
  case AQ_ERR_VOLUME: return "volume check failed";
  case AQ_ERR_UNAVAILABLE: return "feature not built in";
  case AQ_ERR_EXTERNAL: return "external library error";
  case AQ_ERR_ARG: return "invalid argument";
  case AQ_ERR_INTERNAL: return "internal consistency check failed";
  case AQ_STATUS_COUNT: break;
  }
  return "unknown status";
}

void aq_diag_clear(aq_diag *d) {
  if (!d) return;
  d->status = AQ_OK;
  d->file[0] = '\0';
  d->line = 0;
  d->msg[0] = '\0';
}

aq_status aq_diag_set(aq_diag *d, aq_status s, const char *file, int line,
                      const char *fmt, ...) {
  if (!d) return s;
  d->status = s;
  snprintf(d->file, sizeof d->file, "%s", file ? file : "");
  d->line = line;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(d->msg, sizeof d->msg, fmt, ap);
  va_end(ap);
  return s;
}

void aq_diag_format(const aq_diag *d, char *buf, size_t n) {
  if (!buf || n == 0) return;
  if (!d) { buf[0] = '\0'; return; }
  const char *msg = d->msg[0] ? d->msg : aq_strerror(d->status);
  if (d->file[0] && d->line > 0)
    snprintf(buf, n, "%s:%d: error: %s", d->file, d->line, msg);
  else if (d->file[0])
    snprintf(buf, n, "%s: error: %s", d->file, msg);
  else
    snprintf(buf, n, "error: %s", msg);
}
