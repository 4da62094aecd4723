/* aq_json.c -- minimal streaming JSON writer. */
#include "aq_json.h"

#include <inttypes.h>
#include <math.h>

void aq_json_init(aq_json *j, FILE *f) {
  j->f = f;
  j->depth = 0;
  j->first[0] = 1;
  j->misuse = 0;
}

aq_status aq_json_status(const aq_json *j, const char *path, aq_diag *d) {
  if (j->misuse || j->depth != 0)
    return aq_diag_set(d, AQ_ERR_INTERNAL, path, 0,
                       "JSON writer: containers nested deeper than %d or not closed in order",
                       AQ_JSON_MAX_DEPTH);
  return AQ_OK;
}

static void indent(aq_json *j) {
  fputc('\n', j->f);
  for (int i = 0; i < j->depth; i++) fputs("  ", j->f);
}

/* Called before every value or key: comma and newline as needed.  After a
 * key the value follows on the same line (first[depth] == -1). */
static void before_item(aq_json *j) {
  if (j->first[j->depth] == -1) { j->first[j->depth] = 0; return; }
  if (j->depth == 0) return;
  if (!j->first[j->depth]) fputc(',', j->f);
  j->first[j->depth] = 0;
  indent(j);
}

void aq_json_put_string(FILE *f, const char *s) {
  fputc('"', f);
  for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
    switch (*p) {
    case '"': fputs("\\\"", f); break;
    case '\\': fputs("\\\\", f); break;
    case '\n': fputs("\\n", f); break;
    case '\t': fputs("\\t", f); break;
    case '\r': fputs("\\r", f); break;
    default:
      if (*p < 0x20) fprintf(f, "\\u%04x", *p);
      else fputc(*p, f);
    }
  }
  fputc('"', f);
}

void aq_json_key(aq_json *j, const char *key) {
  before_item(j);
  aq_json_put_string(j->f, key);
  fputs(": ", j->f);
  j->first[j->depth] = -1;
}

static void open_container(aq_json *j, char c) {
  before_item(j);
  fputc(c, j->f);
  if (j->depth < AQ_JSON_MAX_DEPTH) j->depth++;
  else j->misuse = 1;
  j->first[j->depth] = 1;
}

static void close_container(aq_json *j, char c) {
  int empty = j->first[j->depth] == 1;
  if (j->depth > 0) j->depth--;
  else j->misuse = 1;
  if (!empty) indent(j);
  fputc(c, j->f);
  if (j->depth == 0) fputc('\n', j->f);
}

void aq_json_begin_object(aq_json *j) { open_container(j, '{'); }
void aq_json_end_object(aq_json *j) { close_container(j, '}'); }
void aq_json_begin_array(aq_json *j) { open_container(j, '['); }
void aq_json_end_array(aq_json *j) { close_container(j, ']'); }

void aq_json_string(aq_json *j, const char *s) {
  before_item(j);
  aq_json_put_string(j->f, s);
}

void aq_json_int(aq_json *j, int64_t v) {
  before_item(j);
  fprintf(j->f, "%" PRId64, v);
}

void aq_json_double(aq_json *j, double v) {
  before_item(j);
  if (isfinite(v)) fprintf(j->f, "%.10g", v);
  else fputs("null", j->f);
}

void aq_json_bool(aq_json *j, int v) {
  before_item(j);
  fputs(v ? "true" : "false", j->f);
}

void aq_json_kv_string(aq_json *j, const char *key, const char *s) { aq_json_key(j, key); aq_json_string(j, s); }
void aq_json_kv_int(aq_json *j, const char *key, int64_t v) { aq_json_key(j, key); aq_json_int(j, v); }
void aq_json_kv_double(aq_json *j, const char *key, double v) { aq_json_key(j, key); aq_json_double(j, v); }
void aq_json_kv_bool(aq_json *j, const char *key, int v) { aq_json_key(j, key); aq_json_bool(j, v); }
