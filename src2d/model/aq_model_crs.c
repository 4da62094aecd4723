/* aq_model_crs.c -- the `crs` statement: the coordinate reference system
 * of the model's coordinates, kept as text for the outputs (.prj, .vtu
 * field data).  src2d knows no GDAL: the text is checked for its form only
 * (an authority code or a quoted WKT); io/ and cli/ interpret it. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_model_priv.h"

/* 1 if s[0..n) is AUTH:CODE, AUTH letters, CODE digits (EPSG:32633). */
static int is_auth_code(const char *s, size_t n) {
  size_t i = 0;
  while (i < n && isalpha((unsigned char)s[i])) i++;
  if (i == 0 || i >= n || s[i] != ':') return 0;
  size_t c0 = ++i;
  while (i < n && isdigit((unsigned char)s[i])) i++;
  return i == n && i > c0;
}

aq_status aq_model_st_crs_(aq_model *m, const aq_tok *t, size_t n, const char *file, int line,
                           int *seen, aq_diag *d) {
  if (*seen)
    return aq_diag_set(d, AQ_ERR_MODEL, file, line, "'crs' given twice (first on line %d)", *seen);
  if (n < 2)
    return aq_diag_set(d, AQ_ERR_SYNTAX, file, line,
                       "wrong number of arguments: expected 'crs EPSG:CODE' or 'crs \"WKT\"'");
  /* the value is the rest of the line as written (tokens point into the
   * text): a WKT has blanks inside its names */
  const char *s = t[1].s;
  size_t len = (size_t)(t[n - 1].s + t[n - 1].n - s);
  const char *v = s;
  size_t vn = len;
  if (len >= 2 && s[0] == '"' && s[len - 1] == '"') {
    v = s + 1;
    vn = len - 2;
    if (vn == 0)
      return aq_diag_set(d, AQ_ERR_MODEL, file, line, "'crs' has an empty WKT between its quotes");
  } else if (n != 2 || !is_auth_code(s, len)) {
    return aq_diag_set(d, AQ_ERR_SYNTAX, file, line,
                       "'crs' takes an authority code (crs EPSG:32633) or a WKT between double "
                       "quotes on one line (crs \"PROJCS[...]\")");
  }
  m->crs = malloc(vn + 1);
  if (!m->crs) return AQ_ERR_NOMEM;
  memcpy(m->crs, v, vn);
  m->crs[vn] = '\0';
  *seen = line;
  return AQ_OK;
}
