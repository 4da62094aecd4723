/* test_json.c -- io/aq_json.h, the streaming JSON writer of report.json:
 * its layout, its escaping, and its status for misuse. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_json.h"
#include "aq_test.h"

/* What the writer put into a memory stream. */
typedef struct sink {
  char *buf;
  size_t len;
  FILE *f;
} sink;

static void sink_open(sink *s) {
  s->buf = NULL;
  s->len = 0;
  s->f = open_memstream(&s->buf, &s->len);
}

static const char *sink_text(sink *s) {
  fflush(s->f);
  return s->buf ? s->buf : "";
}

static void sink_close(sink *s) {
  fclose(s->f);
  free(s->buf);
}

static void objects_put_one_item_a_line_with_commas_between(void) {
  sink s;
  sink_open(&s);
  aq_json j;
  aq_json_init(&j, s.f);
  aq_json_begin_object(&j);
  aq_json_kv_int(&j, "n", -3);
  aq_json_key(&j, "list");
  aq_json_begin_array(&j);
  aq_json_double(&j, 0.5);
  aq_json_bool(&j, 1);
  aq_json_end_array(&j);
  aq_json_key(&j, "empty");
  aq_json_begin_object(&j);
  aq_json_end_object(&j);
  aq_json_end_object(&j);
  const char *want = "{\n  \"n\": -3,\n  \"list\": [\n    0.5,\n    true\n  ],\n"
                     "  \"empty\": {}\n}\n";
  AQ_CHECK_MSG(strcmp(sink_text(&s), want) == 0, "got\n%s", sink_text(&s));
  AQ_CHECK(aq_json_status(&j, "mem", NULL) == AQ_OK);
  sink_close(&s);
}

static void strings_are_escaped_and_null_is_empty(void) {
  sink s;
  sink_open(&s);
  aq_json_put_string(s.f, "a\"b\\c\nd\te\x01");
  aq_json_put_string(s.f, NULL);
  AQ_CHECK_MSG(strcmp(sink_text(&s), "\"a\\\"b\\\\c\\nd\\te\\u0001\"\"\"") == 0, "got %s",
               sink_text(&s));
  sink_close(&s);
}

static void non_finite_numbers_become_null(void) {
  sink s;
  sink_open(&s);
  aq_json j;
  aq_json_init(&j, s.f);
  aq_json_begin_array(&j);
  aq_json_double(&j, NAN);
  aq_json_double(&j, INFINITY);
  aq_json_double(&j, 1e300);
  aq_json_end_array(&j);
  AQ_CHECK_MSG(strcmp(sink_text(&s), "[\n  null,\n  null,\n  1e+300\n]\n") == 0, "got\n%s",
               sink_text(&s));
  sink_close(&s);
}

static void nesting_past_the_limit_is_an_error(void) {
  sink s;
  sink_open(&s);
  aq_json j;
  aq_json_init(&j, s.f);
  for (int k = 0; k < AQ_JSON_MAX_DEPTH; k++) aq_json_begin_array(&j);
  for (int k = 0; k < AQ_JSON_MAX_DEPTH; k++) aq_json_end_array(&j);
  AQ_CHECK(aq_json_status(&j, "mem", NULL) == AQ_OK);
  aq_json_init(&j, s.f);
  for (int k = 0; k <= AQ_JSON_MAX_DEPTH; k++) aq_json_begin_array(&j);
  for (int k = 0; k <= AQ_JSON_MAX_DEPTH; k++) aq_json_end_array(&j);
  aq_diag d;
  aq_diag_clear(&d);
  AQ_CHECK(aq_json_status(&j, "mem", &d) == AQ_ERR_INTERNAL);
  AQ_CHECK(strstr(d.msg, "nested deeper") != NULL);
  sink_close(&s);
}

static void unclosed_or_overclosed_containers_are_an_error(void) {
  sink s;
  sink_open(&s);
  aq_json j;
  aq_json_init(&j, s.f);
  aq_json_begin_object(&j);
  AQ_CHECK(aq_json_status(&j, "mem", NULL) == AQ_ERR_INTERNAL);
  aq_json_init(&j, s.f);
  aq_json_end_array(&j);
  AQ_CHECK(aq_json_status(&j, "mem", NULL) == AQ_ERR_INTERNAL);
  sink_close(&s);
}

int main(void) {
  objects_put_one_item_a_line_with_commas_between();
  strings_are_escaped_and_null_is_empty();
  non_finite_numbers_become_null();
  nesting_past_the_limit_is_an_error();
  unclosed_or_overclosed_containers_are_an_error();
  return aq_test_result("test_json");
}
