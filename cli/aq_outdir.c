/* aq_outdir.c -- the output folder made whole or not at all (aq_outdir.h). */
#define _GNU_SOURCE /* renameat2, nftw */
#include "aq_outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The names a run writes into its folder, and the temporaries of earlier
 * aqmesh versions (NAME.tmp-XXXXXX, mf6.old-XXXXXX): a folder holding
 * nothing else may be replaced. */
static int is_aqmesh_name(const char *n) {
  static const char *const names[] = {"mesh2d.vtu", "mesh2d.svg", "mesh2d.msh", "mesh3d.vtu",
                                      "mesh3d.msh", "mesh3d.png", "mesh3d_section.png", "report.json",
                                      "rivers.json", "mf6", "mesh2d.prj", "mesh3d.prj"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (!strcmp(n, names[i])) return 1;
  size_t len = strlen(n);
  if (!strncmp(n, "mesh3d_", 7) && len > 11 && !strcmp(n + len - 4, ".vtu")) return 1;
  return strstr(n, ".tmp-") != NULL || !strncmp(n, "mf6.old-", 8);
}

/* Visit the entries of folder final that aqmesh did not write.  Files and
 * symbolic links are the user's and move into the new folder with the run
 * (carried into stage by a hard link or a copy of the link, so a run
 * stopped before the swap leaves them where they were); with stage NULL
 * they are only checked.  A foreign folder is refused: it is no place for
 * a run that replaces the folder whole. */
static aq_status for_each_foreign(const char *final, const char *stage, aq_diag *d) {
  DIR *dh = opendir(final);
  if (!dh) return aq_diag_set(d, AQ_ERR_IO, final, 0, "cannot read the output folder: %s", strerror(errno));
  struct dirent *de;
  aq_status s = AQ_OK;
  char from[4096], to[4096], target[4096];
  while (!s && (de = readdir(dh))) {
    const char *n = de->d_name;
    if (!strcmp(n, ".") || !strcmp(n, "..") || is_aqmesh_name(n)) continue;
    struct stat st;
    int k = snprintf(from, sizeof from, "%s/%s", final, n);
    if (k < 0 || (size_t)k >= sizeof from || lstat(from, &st) != 0) continue;
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
      s = aq_diag_set(d, AQ_ERR_ARG, final, 0,
                      "the output folder holds the folder '%s', which aqmesh did not write; a run "
                      "replaces the whole folder, so give a new one with -o", n);
      break;
    }
    if (!stage) continue;
    k = snprintf(to, sizeof to, "%s/%s", stage, n);
    if (k < 0 || (size_t)k >= sizeof to) continue;
    ssize_t len = S_ISLNK(st.st_mode) ? readlink(from, target, sizeof target - 1) : 0;
    if (len >= 0) target[len] = '\0';
    int r = S_ISLNK(st.st_mode) ? (len < 0 ? -1 : symlink(target, to)) : link(from, to);
    if (r != 0)
      s = aq_diag_set(d, AQ_ERR_IO, from, 0, "cannot keep this file in the new output folder: %s",
                      strerror(errno));
  }
  closedir(dh);
  return s;
}

aq_status aq_outdir_check(const char *final, aq_diag *d) {
  size_t n = strlen(final);
  while (n > 1 && final[n - 1] == '/') n--;
  const char *base = final + n;
  while (base > final && base[-1] != '/') base--;
  size_t nb = (size_t)(final + n - base);
  if (n == 0 || (nb == 1 && base[0] == '.') || (nb == 2 && !strncmp(base, "..", 2)) ||
      (n == 1 && final[0] == '/'))
    return aq_diag_set(d, AQ_ERR_ARG, final, 0, "the output folder needs a name of its own "
                       "(a run replaces the whole folder)");
  struct stat st;
  if (stat(final, &st) != 0) {
    if (errno == ENOENT) return AQ_OK;
    return aq_diag_set(d, AQ_ERR_IO, final, 0, "cannot use the output folder: %s", strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) return aq_diag_set(d, AQ_ERR_IO, final, 0, "output path exists and is not a folder");
  return for_each_foreign(final, NULL, d);
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw) {
  (void)st; (void)flag; (void)ftw;
  remove(path);
  return 0;
}

/* Remove path and everything below it (no symbolic link is followed). */
static void remove_tree(const char *path) { nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS); }

/* Create dir and any missing parents (like mkdir -p). */
static aq_status make_dirs(char *p, aq_diag *d) {
  size_t n = strlen(p);
  for (size_t i = 1; i <= n; i++) {
    if (p[i] != '/' && p[i] != '\0') continue;
    char c = p[i];
    p[i] = '\0';
    int bad = mkdir(p, 0777) != 0 && errno != EEXIST;
    int err = errno;
    p[i] = c;
    if (bad) return aq_diag_set(d, AQ_ERR_IO, p, 0, "cannot create output folder: %s", strerror(err));
  }
  return AQ_OK;
}

/* "FINAL.KIND-PID-" (caller frees), the prefix of a staging or old folder. */
static char *prefix(const char *final, const char *kind, pid_t pid) {
  size_t n = strlen(final) + 40;
  char *p = malloc(n);
  if (p) snprintf(p, n, "%s.%s-%ld-", final, kind, (long)pid);
  return p;
}

/* Remove every entry final.KIND-PID-* of the given pid (0: of dead pids);
 * with put_back, the first one is renamed to final instead when final is
 * missing (the fallback swap was stopped between its renames). */
/* Whether process pid is gone: no such process, or one that has exited and
 * waits to be reaped (a zombie, on Linux). */
static int process_gone(long pid) {
  if (kill((pid_t)pid, 0) != 0 && errno == ESRCH) return 1;
  char path[64], buf[256];
  snprintf(path, sizeof path, "/proc/%ld/stat", pid);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  const char *paren = strrchr(buf, ')'); /* "PID (COMM) STATE ..." */
  return paren && paren[1] == ' ' && (paren[2] == 'Z' || paren[2] == 'X');
}

static void remove_kind(const char *final, const char *kind, pid_t pid, int put_back) {
  char *dir = strdup(final);
  if (!dir) return;
  char *slash = strrchr(dir, '/');
  const char *base = slash ? slash + 1 : dir;
  const char *parent = slash ? (slash == dir ? "/" : dir) : ".";
  if (slash) *slash = '\0';
  size_t nbase = strlen(base), nkind = strlen(kind);
  DIR *dh = opendir(parent);
  struct dirent *de;
  while (dh && (de = readdir(dh))) {
    const char *n = de->d_name;
    if (strncmp(n, base, nbase) || n[nbase] != '.' || strncmp(n + nbase + 1, kind, nkind) ||
        n[nbase + 1 + nkind] != '-')
      continue;
    char *end;
    long p = strtol(n + nbase + 2 + nkind, &end, 10);
    if (*end != '-' || p <= 0) continue;
    if (pid ? p != (long)pid : !process_gone(p)) continue;
    size_t len = strlen(parent) + strlen(n) + 2;
    char *path = malloc(len);
    if (!path) break;
    snprintf(path, len, "%s/%s", parent, n);
    if (!(put_back && access(final, F_OK) != 0 && rename(path, final) == 0)) remove_tree(path);
    free(path);
  }
  if (dh) closedir(dh);
  free(dir);
}

void aq_outdir_remove_stale(const char *final, pid_t pid) {
  remove_kind(final, "old", pid, 1);
  remove_kind(final, "tmp", pid, 0);
}

aq_status aq_outdir_begin(aq_outdir *o, const char *final, aq_diag *d) {
  memset(o, 0, sizeof *o);
  size_t n = strlen(final);
  while (n > 1 && final[n - 1] == '/') n--;
  aq_status s = aq_outdir_check(final, d);
  if (s) return s;
  o->final = malloc(n + 1);
  char *pre = NULL, *stage = NULL;
  if (o->final) {
    memcpy(o->final, final, n);
    o->final[n] = '\0';
    pre = prefix(o->final, "tmp", getpid());
  }
  stage = pre ? realloc(pre, strlen(pre) + 7) : NULL;
  if (!stage) {
    free(pre);
    aq_outdir_free(o);
    return aq_diag_set(d, AQ_ERR_NOMEM, final, 0, "out of memory");
  }
  strcat(stage, "XXXXXX");
  char *slash = strrchr(stage, '/');
  if (slash && slash != stage) {
    *slash = '\0';
    s = make_dirs(stage, d);
    *slash = '/';
  }
  if (!s) aq_outdir_remove_stale(o->final, 0);
  if (!s && !mkdtemp(stage))
    s = aq_diag_set(d, AQ_ERR_IO, o->final, 0, "cannot create the output folder: %s", strerror(errno));
  if (s) {
    free(stage);
    aq_outdir_free(o);
    return s;
  }
  chmod(stage, 0755); /* mkdtemp makes it private; the folder is an ordinary output */
  o->stage = stage;
  return AQ_OK;
}

/* Without RENAME_EXCHANGE (a file system that lacks it): final is moved
 * aside to FINAL.old-PID-XXXXXX, the stage renamed in, the old one removed;
 * aq_outdir_remove_stale puts the old one back if a kill lands between. */
static int swap_by_two_renames(aq_outdir *o) {
  char *old = prefix(o->final, "old", getpid());
  char *t = old ? realloc(old, strlen(old) + 7) : NULL;
  if (!t) {
    free(old);
    errno = ENOMEM;
    return -1;
  }
  strcat(t, "XXXXXX");
  int r = -1;
  if (mkdtemp(t) && rename(o->final, t) == 0) {
    r = rename(o->stage, o->final);
    int err = errno;
    if (r != 0) rename(t, o->final);
    else remove_tree(t);
    errno = err;
  }
  if (r != 0) rmdir(t);
  free(t);
  return r;
}

aq_status aq_outdir_commit(aq_outdir *o, aq_diag *d) {
  struct stat st;
  int r;
  if (lstat(o->final, &st) != 0 && errno == ENOENT) {
    r = rename(o->stage, o->final);
    if (r == 0) {
      free(o->stage);
      o->stage = NULL;
    }
  } else {
    aq_status s = for_each_foreign(o->final, o->stage, d);
    if (s) {
      aq_outdir_free(o);
      return s;
    }
    r = renameat2(AT_FDCWD, o->stage, AT_FDCWD, o->final, RENAME_EXCHANGE);
    if (r != 0 && (errno == EINVAL || errno == ENOSYS)) {
      r = swap_by_two_renames(o);
      if (r == 0) {
        free(o->stage);
        o->stage = NULL;
      }
    }
    /* after the exchange the stage holds the old folder: freeing o removes it */
  }
  if (r != 0) {
    aq_status s = aq_diag_set(d, AQ_ERR_IO, o->final, 0, "cannot put the output folder in place: %s",
                              strerror(errno));
    aq_outdir_free(o);
    return s;
  }
  aq_outdir_free(o);
  return AQ_OK;
}

void aq_outdir_free(aq_outdir *o) {
  if (o->stage) remove_tree(o->stage);
  free(o->stage);
  free(o->final);
  memset(o, 0, sizeof *o);
}
