/* aq_svg_out.c -- the SVG picture's buffered writer (aq_svg_priv.h). */
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "aq_svg_priv.h"

void svg_out_set_precision(svg_out *o, double px_per_unit, double amax) {
  double step = 0.05 / px_per_unit;
  int dec = (int)ceil(-log10(step));
  if (dec < 0) dec = 0;
  if (dec > 12) dec = 12;
  while (dec > 0 && amax * pow(10.0, dec) > 1e17) dec--;
  o->dec = dec;
  o->scale = pow(10.0, dec);
}

void svg_out_flush(svg_out *o) {
  if (o->n) fwrite(o->buf, 1, o->n, o->f);
  o->n = 0;
}

void svg_out_str(svg_out *o, const char *s) {
  size_t len = strlen(s);
  if (o->n + len > sizeof o->buf) svg_out_flush(o);
  if (len > sizeof o->buf) { fwrite(s, 1, len, o->f); return; }
  memcpy(o->buf + o->n, s, len);
  o->n += len;
}

void svg_out_text(svg_out *o, const char *s) {
  char one[2] = {0, 0};
  for (; s && *s; s++) {
    switch (*s) {
    case '&': svg_out_str(o, "&amp;"); break;
    case '<': svg_out_str(o, "&lt;"); break;
    case '>': svg_out_str(o, "&gt;"); break;
    case '"': svg_out_str(o, "&quot;"); break;
    default:
      /* control characters are not allowed in XML 1.0 */
      one[0] = (unsigned char)*s < 0x20 ? ' ' : *s;
      svg_out_str(o, one);
    }
  }
}

/* Short items go through buf; one longer than tmp is printed straight to
 * the file after a flush, so nothing is ever cut off. */
void svg_out_fmt(svg_out *o, const char *fmt, ...) {
  char tmp[512];
  va_list ap, again;
  va_start(ap, fmt);
  va_copy(again, ap);
  int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
  va_end(ap);
  if (n >= 0 && (size_t)n < sizeof tmp) {
    svg_out_str(o, tmp);
  } else {
    svg_out_flush(o);
    vfprintf(o->f, fmt, again);
  }
  va_end(again);
}

void svg_out_fixed(svg_out *o, long long q, char sep) {
  if (o->n + 48 > sizeof o->buf) svg_out_flush(o);
  char *p = o->buf + o->n;
  unsigned long long u = q < 0 ? 0ull - (unsigned long long)q : (unsigned long long)q;
  if (q < 0) *p++ = '-';
  char digits[32];
  int nd = 0;
  do { digits[nd++] = (char)('0' + u % 10); u /= 10; } while (u > 0);
  while (nd <= o->dec) digits[nd++] = '0';        /* at least one integer digit */
  int first = 0;                                   /* trim trailing zero decimals */
  while (first < o->dec && digits[first] == '0') first++;
  for (int i = nd - 1; i >= o->dec; i--) *p++ = digits[i];
  if (first < o->dec) {
    *p++ = '.';
    for (int i = o->dec - 1; i >= first; i--) *p++ = digits[i];
  }
  *p++ = sep;
  o->n = (size_t)(p - o->buf);
}

long long svg_fx(const svg_out *o, double v) { return llround(v * o->scale); }

void svg_out_num(svg_out *o, double v, char sep) { svg_out_fixed(o, svg_fx(o, v), sep); }
