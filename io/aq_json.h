/* aq_json.h -- a minimal streaming JSON writer (report.json is written
 * with it).  Keys and values are written in order; the writer inserts
 * commas and indentation, one item a line.  Strings are escaped.
 * Non-finite numbers become null.  The writer only formats: the caller
 * owns the FILE (aq_atomic.h checks that every write reached the disk). */
#ifndef AQ_JSON_H
#define AQ_JSON_H

#include <stdint.h>
#include <stdio.h>

#include "aq_status.h"

/* Deepest nesting of objects and arrays the writer follows. */
#define AQ_JSON_MAX_DEPTH 63

typedef struct aq_json {
  FILE *f;         /* not owned                                    */
  int depth;       /* current nesting depth                        */
  int first[AQ_JSON_MAX_DEPTH + 1]; /* 1 while no item was written at that depth */
  int misuse;      /* set when nesting went past AQ_JSON_MAX_DEPTH or a
                      container was closed that was not open      */
} aq_json;

void aq_json_init(aq_json *j, FILE *f);

/* s as a JSON string literal (quoted and escaped; NULL as ""), for writers
 * that lay out their JSON themselves (rivers.json). */
void aq_json_put_string(FILE *f, const char *s);
void aq_json_key(aq_json *j, const char *key);      /* "key": (inside an object) */
void aq_json_begin_object(aq_json *j);
void aq_json_end_object(aq_json *j);
void aq_json_begin_array(aq_json *j);
void aq_json_end_array(aq_json *j);
void aq_json_string(aq_json *j, const char *s);
void aq_json_int(aq_json *j, int64_t v);
void aq_json_double(aq_json *j, double v);
void aq_json_bool(aq_json *j, int v);

/* After the last item: AQ_OK when every container was closed and none
 * went past AQ_JSON_MAX_DEPTH, else AQ_ERR_INTERNAL with d naming path
 * (the text written is then not valid JSON).  Write errors are the
 * FILE's (aq_atomic_commit checks them). */
aq_status aq_json_status(const aq_json *j, const char *path, aq_diag *d);

/* Shorthands for "key": value inside an object. */
void aq_json_kv_string(aq_json *j, const char *key, const char *s);
void aq_json_kv_int(aq_json *j, const char *key, int64_t v);
void aq_json_kv_double(aq_json *j, const char *key, double v);
void aq_json_kv_bool(aq_json *j, const char *key, int v);

#endif
