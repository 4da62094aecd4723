/* aq_meta.c -- metamorphic variants of model text (see aq_meta.h).
 *
 * The text is split into statements (one per line, tokens separated by
 * blanks, `#` comments dropped), changed as a list of token lists, and
 * written back.  Numbers are written with %.17g, so nothing but the
 * transformation itself changes a coordinate.
 */
#include "aq_meta.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct stmt { int ntok; char **tok; } stmt;
typedef struct prog { int n; stmt *s; } prog;

static uint64_t mix(uint64_t *s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
static int below(uint64_t *s, int n) { return n > 0 ? (int)(mix(s) % (uint64_t)n) : 0; }

static char *dup_n(const char *p, size_t n) {
  char *r = malloc(n + 1);
  if (r) { memcpy(r, p, n); r[n] = 0; }
  return r;
}

static int parse(const char *text, prog *p) {
  int cap = 64;
  p->n = 0;
  p->s = malloc((size_t)cap * sizeof *p->s);
  if (!p->s) return 0;
  for (const char *line = text; *line;) {
    const char *end = strchr(line, '\n');
    if (!end) end = line + strlen(line);
    const char *hash = memchr(line, '#', (size_t)(end - line));
    const char *stop = hash ? hash : end;
    stmt st = {0, NULL};
    int tcap = 0;
    for (const char *q = line; q < stop;) {
      while (q < stop && (*q == ' ' || *q == '\t' || *q == '\r')) q++;
      const char *t0 = q;
      while (q < stop && *q != ' ' && *q != '\t' && *q != '\r') q++;
      if (q == t0) break;
      if (st.ntok == tcap) {
        tcap = tcap * 2 + 8;
        char **nt = realloc(st.tok, (size_t)tcap * sizeof *nt);
        if (!nt) return 0;
        st.tok = nt;
      }
      if (!(st.tok[st.ntok++] = dup_n(t0, (size_t)(q - t0)))) return 0;
    }
    if (st.ntok > 0) {
      if (p->n == cap) {
        cap *= 2;
        stmt *ns = realloc(p->s, (size_t)cap * sizeof *ns);
        if (!ns) return 0;
        p->s = ns;
      }
      p->s[p->n++] = st;
    }
    line = *end ? end + 1 : end;
  }
  return 1;
}

static void prog_free(prog *p) {
  for (int i = 0; i < p->n; i++) {
    for (int k = 0; k < p->s[i].ntok; k++) free(p->s[i].tok[k]);
    free(p->s[i].tok);
  }
  free(p->s);
}

static char *write_text(const prog *p) {
  size_t n = 1;
  for (int i = 0; i < p->n; i++)
    for (int k = 0; k < p->s[i].ntok; k++) n += strlen(p->s[i].tok[k]) + 1;
  char *out = malloc(n), *w = out;
  if (!out) return NULL;
  for (int i = 0; i < p->n; i++)
    for (int k = 0; k < p->s[i].ntok; k++) {
      size_t l = strlen(p->s[i].tok[k]);
      memcpy(w, p->s[i].tok[k], l);
      w += l;
      *w++ = k + 1 < p->s[i].ntok ? ' ' : '\n';
    }
  *w = 0;
  return out;
}

static int is(const stmt *s, const char *kw) { return strcmp(s->tok[0], kw) == 0; }

/* First token of the point-id list of a statement, or -1 (not a list). */
static int ids_from(const stmt *s) {
  if (is(s, "loop") || is(s, "curve")) return 1;
  if (is(s, "well")) return 1;
  if (is(s, "river")) return s->ntok > 3 && strcmp(s->tok[2], "width") == 0 ? 4 : 2;
  return -1;
}

static int set_num(char **tok, double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.17g", v);
  char *t = dup_n(buf, strlen(buf));
  if (!t) return 0;
  free(*tok);
  *tok = t;
  return 1;
}

static void rotate_tokens(char **t, int n, int k) {
  for (int r = 0; r < k; r++) {
    char *first = t[0];
    memmove(t, t + 1, (size_t)(n - 1) * sizeof *t);
    t[n - 1] = first;
  }
}

static void reverse_tokens(char **t, int n) {
  for (int i = 0, j = n - 1; i < j; i++, j--) { char *x = t[i]; t[i] = t[j]; t[j] = x; }
}

static int renumber(prog *p, uint64_t *rs) {
  int np = 0;
  for (int i = 0; i < p->n; i++) np += is(&p->s[i], "point");
  long *old = malloc(((size_t)np + 1) * sizeof *old), *nw = malloc(((size_t)np + 1) * sizeof *nw);
  if (!old || !nw) { free(old); free(nw); return 0; }
  int k = 0;
  for (int i = 0; i < p->n; i++)
    if (is(&p->s[i], "point")) old[k] = nw[k] = strtol(p->s[i].tok[1], NULL, 10), k++;
  for (int i = np - 1; i > 0; i--) { int j = below(rs, i + 1); long x = nw[i]; nw[i] = nw[j]; nw[j] = x; }
  int ok = 1;
  for (int i = 0; i < p->n && ok; i++) {
    stmt *s = &p->s[i];
    int from = is(s, "point") ? 1 : ids_from(s), to = is(s, "point") ? 2 : s->ntok;
    for (int t = from; from > 0 && t < to && ok; t++) {
      long id = strtol(s->tok[t], NULL, 10);
      for (int q = 0; q < np; q++)
        if (old[q] == id) { ok = set_num(&s->tok[t], (double)nw[q]); break; }
    }
  }
  /* shuffle the point statements among their own places */
  int *slot = malloc(((size_t)np + 1) * sizeof *slot);
  ok = ok && slot;
  if (slot) {
    k = 0;
    for (int i = 0; i < p->n; i++) if (is(&p->s[i], "point")) slot[k++] = i;
    for (int i = np - 1; i > 0; i--) {
      int j = below(rs, i + 1);
      stmt x = p->s[slot[i]]; p->s[slot[i]] = p->s[slot[j]]; p->s[slot[j]] = x;
    }
  }
  free(slot); free(old); free(nw);
  return ok;
}

/* Domain blocks (a domain statement and the loops after it) shuffled in
 * the places the blocks took together. */
static int reorder(prog *p, uint64_t *rs) {
  int first = -1, last = -1, nb = 0;
  for (int i = 0; i < p->n; i++)
    if (is(&p->s[i], "domain") || is(&p->s[i], "loop")) {
      if (first < 0) first = i;
      last = i;
      nb += is(&p->s[i], "domain");
    }
  if (nb < 2) return 1;
  int span = last - first + 1, *bstart = malloc(((size_t)nb + 1) * sizeof *bstart);
  stmt *blk = malloc((size_t)span * sizeof *blk), *outb = malloc((size_t)span * sizeof *outb);
  int *order = malloc((size_t)nb * sizeof *order);
  if (!bstart || !blk || !outb || !order) { free(bstart); free(blk); free(outb); free(order); return 0; }
  /* statements among the blocks that are neither (a curve between two
   * domains, say) are kept with the block before them */
  int b = 0;
  for (int i = first; i <= last; i++) {
    blk[i - first] = p->s[i];
    if (is(&p->s[i], "domain")) bstart[b++] = i - first;
  }
  bstart[nb] = span;
  for (int i = 0; i < nb; i++) order[i] = i;
  for (int i = nb - 1; i > 0; i--) { int j = below(rs, i + 1); int x = order[i]; order[i] = order[j]; order[j] = x; }
  int w = 0;
  for (int i = 0; i < nb; i++)
    for (int k = bstart[order[i]]; k < bstart[order[i] + 1]; k++) outb[w++] = blk[k];
  memcpy(p->s + first, outb, (size_t)w * sizeof *outb);
  free(bstart); free(blk); free(outb); free(order);
  return 1;
}

char *aq_meta_variant(const char *text, aq_meta_kind kind, uint64_t seed, double a, double b) {
  prog p;
  uint64_t rs = seed * 0x2545F4914F6CDD1Dull + 12345;
  if (!parse(text, &p)) { prog_free(&p); return NULL; }
  int ok = 1, reversed = 0, nloops = 0;
  const char *prev_last = NULL;
  for (int i = 0; i < p.n && ok; i++) {
    stmt *s = &p.s[i];
    if (is(s, "loop")) {
      nloops++;
      for (int k = 1; kind == AQ_META_CHAIN && prev_last && k < s->ntok; k++)
        if (!strcmp(s->tok[k], prev_last)) { rotate_tokens(s->tok + 1, s->ntok - 1, k - 1); break; }
      prev_last = s->tok[s->ntok - 1];
      if (kind == AQ_META_ROTATE) rotate_tokens(s->tok + 1, s->ntok - 1, below(&rs, s->ntok - 1));
      if (kind == AQ_META_REVERSE && below(&rs, 2)) { reverse_tokens(s->tok + 1, s->ntok - 1); reversed++; }
    }
    if (is(s, "point") && s->ntok >= 5) {
      double x = strtod(s->tok[2], NULL), y = strtod(s->tok[3], NULL), h = strtod(s->tok[4], NULL);
      if (kind == AQ_META_TRANSLATE) ok = set_num(&s->tok[2], x + a) && set_num(&s->tok[3], y + b);
      if (kind == AQ_META_SCALE)
        ok = set_num(&s->tok[2], x * a) && set_num(&s->tok[3], y * a) && set_num(&s->tok[4], h * a);
    }
    if (kind == AQ_META_SCALE && is(s, "river") && s->ntok > 3 && !strcmp(s->tok[2], "width"))
      ok = set_num(&s->tok[3], strtod(s->tok[3], NULL) * a);
  }
  if (kind == AQ_META_REVERSE && !reversed && nloops > 0)
    for (int i = 0; i < p.n; i++)
      if (is(&p.s[i], "loop")) { reverse_tokens(p.s[i].tok + 1, p.s[i].ntok - 1); break; }
  if (ok && kind == AQ_META_RENUMBER) ok = renumber(&p, &rs);
  if (ok && kind == AQ_META_REORDER) ok = reorder(&p, &rs);
  char *out = ok ? write_text(&p) : NULL;
  prog_free(&p);
  return out;
}
