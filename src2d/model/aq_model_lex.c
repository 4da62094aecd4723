/* aq_model_lex.c -- tokens of the model file: strict decimal numbers,
 * integers, names; see aq_model_priv.h. */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model_priv.h"

int aq_tok_is(const aq_tok *t, const char *w) {
  size_t n = strlen(w);
  return t->n == n && memcmp(t->s, w, n) == 0;
}

char *aq_tok_dup(const aq_tok *t) {
  char *s = malloc(t->n + 1);
  if (s) {
    memcpy(s, t->s, t->n);
    s[t->n] = '\0';
  }
  return s;
}

/* Copy a token into buf for messages, shortened if long. */
const char *aq_tok_show(const aq_tok *t, char *buf, size_t n) {
  size_t k = t->n < n - 1 ? t->n : n - 1;
  memcpy(buf, t->s, k);
  buf[k] = '\0';
  return buf;
}

/* Parse a strict decimal number (no hex, nan, inf, no trailing junk). */
int aq_tok_number(const aq_tok *t, double *out) {
  size_t i = 0, n = t->n;
  const char *s = t->s;
  if (i < n && (s[i] == '+' || s[i] == '-')) i++;
  size_t d0 = i;
  while (i < n && isdigit((unsigned char)s[i])) i++;
  size_t nd = i - d0;
  if (i < n && s[i] == '.') {
    i++;
    size_t f0 = i;
    while (i < n && isdigit((unsigned char)s[i])) i++;
    nd += i - f0;
  }
  if (nd == 0) return 0;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    i++;
    if (i < n && (s[i] == '+' || s[i] == '-')) i++;
    size_t e0 = i;
    while (i < n && isdigit((unsigned char)s[i])) i++;
    if (i == e0) return 0;
  }
  if (i != n || n >= 256) return 0;
  char buf[256];
  memcpy(buf, s, n);
  buf[n] = '\0';
  double v = strtod(buf, NULL);
  if (!isfinite(v)) return 0;
  *out = v;
  return 1;
}

/* Parse a decimal integer that fits an int32. */
int aq_tok_int(const aq_tok *t, int32_t *out) {
  size_t i = 0, n = t->n;
  const char *s = t->s;
  int neg = 0;
  if (i < n && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
  if (i == n) return 0;
  long long v = 0;
  for (; i < n; i++) {
    if (!isdigit((unsigned char)s[i])) return 0;
    v = v * 10 + (s[i] - '0');
    if (v > (long long)INT32_MAX + 1) return 0;
  }
  if (neg) v = -v;
  if (v > INT32_MAX || v < INT32_MIN) return 0;
  *out = (int32_t)v;
  return 1;
}

int aq_tok_name(const aq_tok *t) {
  if (t->n == 0) return 0;
  unsigned char c = (unsigned char)t->s[0];
  if (!(isalpha(c) || c == '_')) return 0;
  for (size_t i = 1; i < t->n; i++) {
    c = (unsigned char)t->s[i];
    if (!(isalnum(c) || c == '_' || c == '.' || c == '-')) return 0;
  }
  return 1;
}

