/* fuzz_model.c -- libFuzzer target: the model reader (aq_model_parse) on
 * any bytes.  A model it accepts must pass aq_model_check; anything else
 * must be an error with a message, never a crash, leak or undefined
 * behaviour (the build adds ASan and UBSan). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0'; /* the parser takes a NUL-terminated buffer */
  aq_model *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_model_parse(text, "fuzz.aqm", &m, &d);
  if (s == AQ_OK) {
    aq_diag c;
    aq_diag_clear(&c);
    if (aq_model_check(m, &c) != AQ_OK) abort(); /* an accepted model is consistent */
  } else if (!d.msg[0]) {
    abort(); /* every error says why */
  }
  aq_model_destroy(m);
  free(text);
  return 0;
}
