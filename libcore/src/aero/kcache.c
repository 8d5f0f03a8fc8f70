/* kcache.c: the host-shared store of the sector BEM's root-table chunks
 * (ys__kcache.h; docs/performance.md, "Root tables shared by a host's
 * workers").
 *
 * A slot's file (layout below) is mapped shared by every process that uses
 * the slot, and its tables' arrays are the mapping itself: a chunk another
 * process wrote is read in place, after its checksum (the chunk's mark) is
 * verified once per process. A chunk is written in place too, but only to
 * pages allocated first with fallocate, so that a full file system fails
 * the allocation (the page then becomes a private copy, mremap'ed over the
 * shared one) instead of a write faulting with SIGBUS; its mark, set after
 * the nodes with release order, says the pages exist. Two processes that
 * build the same chunk write the same bytes (a chunk's bits depend only on
 * what the file's key covers); a claim (the builder's pid and the time,
 * swapped into the mark; taken over when the pid is gone or the claim is
 * stale) keeps them from doing so. The folder's budget is a counter in a small mapped file, fully
 * written when made (its page exists, so its atomics cannot fault). */
#define _GNU_SOURCE
#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <fenv.h>
#include <link.h>
#include <openssl/evp.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/statfs.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>
#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

#include "yawsweep/rotor.h"
#include "yawsweep/status.h"
#include "ys__kcache.h"
#include "ys__kmom.h"

#define KC_FORMAT      2u
#define KC_HEADER      4096u
#define KC_BUDGET_MAG  0x544547445542594bull
#define KC_MAX_DEFAULT ((uint64_t)1 << 30) /* where the file system's size is unknown */
#define KC_NN          ((int64_t)2 * YS__KTABLE_N + 1)
#define KC_CHUNKS      ((KC_NN + YS__KCHUNK - 1) / YS__KCHUNK)
#define KC_PAGE        4096u

static const char KC_MAGIC[8] = {'Y', 'S', 'K', 'T', 'C', 'A', 'C', 'H'};

/* ---- the process's setting and totals ---- */

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static char g_dir[4096];
static uint64_t g_cap;
static int g_on;
static int g_dirfd = -1; /* the folder, opened once (O_NOFOLLOW): every file is opened in it */

static _Atomic uint64_t s_built, s_read, s_written, s_rejected, s_full, s_files, s_replaced,
    s_evicted, s_refused, s_deferred, s_privatized;

void ys__kcache_count_built(void)
{
  atomic_fetch_add_explicit(&s_built, 1, memory_order_relaxed);
}

void ys_table_cache_get_stats(ys_table_cache_stats *o)
{
  o->built = atomic_load(&s_built);
  o->read = atomic_load(&s_read);
  o->written = atomic_load(&s_written);
  o->rejected = atomic_load(&s_rejected);
  o->full = atomic_load(&s_full);
  o->files = atomic_load(&s_files);
  o->replaced = atomic_load(&s_replaced);
  o->evicted = atomic_load(&s_evicted);
  o->refused = atomic_load(&s_refused);
  o->deferred = atomic_load(&s_deferred);
  o->privatized = atomic_load(&s_privatized);
}

const char *ys_table_cache_default_dir(char *buf, size_t n)
{
  const char *e = getenv("YAWSWEEP_TABLE_CACHE");
  if (e && strcmp(e, "off") == 0)
    return NULL;
  if (e && *e)
    snprintf(buf, n, "%s", e);
  else
    snprintf(buf, n, "/dev/shm/yawsweep-%lu", (unsigned long)geteuid());
  return buf;
}

static void why_set(char *why, size_t n, const char *fmt, const char *a, const char *b)
{
  if (why && n > 0)
    snprintf(why, n, fmt, a, b);
}

/* mkdir -p, each folder made 0700. @retval 0, -1 (errno) */
static int mkdir_parents(const char *dir)
{
  char p[4096];
  snprintf(p, sizeof(p), "%s", dir);
  for (char *s = p + 1; *s; s++)
    if (*s == '/') {
      *s = '\0';
      if (mkdir(p, 0700) != 0 && errno != EEXIST)
        return -1;
      *s = '/';
    }
  return mkdir(p, 0700);
}

int ys_table_cache_use(const char *dir, uint64_t max_bytes, char *why, size_t why_size)
{
  if (why && why_size > 0)
    why[0] = '\0';
  if (dir == NULL) {
    pthread_mutex_lock(&g_lock);
    g_on = 0;
    g_dir[0] = '\0';
    if (g_dirfd >= 0)
      close(g_dirfd);
    g_dirfd = -1;
    pthread_mutex_unlock(&g_lock);
    return YS_OK;
  }
  if (!*dir || strlen(dir) + 80 >= sizeof(g_dir)) {
    why_set(why, why_size, "table cache folder '%s': %s", dir, "empty or too long a path");
    return YS_ERR_INVAL;
  }
  if (mkdir_parents(dir) != 0 && errno != EEXIST) {
    why_set(why, why_size, "table cache folder '%s': %s", dir, strerror(errno));
    return YS_ERR_IO;
  }
  /* Opened once, not followed if a link: the files are then opened in
   * this folder, whatever happens to its path later. */
  const int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  struct stat sb;
  if (dfd < 0 || fstat(dfd, &sb) != 0) {
    why_set(why, why_size, "table cache folder '%s': %s", dir,
            errno == ENOTDIR || errno == ELOOP ? "not a directory" : strerror(errno));
    if (dfd >= 0)
      close(dfd);
    return YS_ERR_IO;
  }
  if (sb.st_uid != geteuid() || (sb.st_mode & 022) != 0) {
    /* Another user's folder, or one others can write: its files could
     * hold anything, and ours would be theirs to change. */
    why_set(why, why_size, "table cache folder '%s': %s", dir,
            sb.st_uid != geteuid() ? "owned by another user" : "writable by other users");
    close(dfd);
    return YS_ERR_IO;
  }
  if (faccessat(dfd, ".", R_OK | W_OK | X_OK, 0) != 0) {
    why_set(why, why_size, "table cache folder '%s': %s", dir, strerror(errno));
    close(dfd);
    return YS_ERR_IO;
  }
  uint64_t cap = max_bytes;
  if (cap == 0) {
    /* A quarter of the file system (of /dev/shm: an eighth of the host's
     * memory by default). The workers' tables live in these pages instead
     * of each worker's own memory, so the budget is not memory on top. */
    struct statvfs vs;
    cap = KC_MAX_DEFAULT;
    if (fstatvfs(dfd, &vs) == 0 && vs.f_blocks > 0)
      cap = (uint64_t)vs.f_blocks * vs.f_frsize / 4;
  }
  pthread_mutex_lock(&g_lock);
  snprintf(g_dir, sizeof(g_dir), "%s", dir);
  g_cap = cap;
  g_on = 1;
  if (g_dirfd >= 0)
    close(g_dirfd);
  g_dirfd = dfd;
  pthread_mutex_unlock(&g_lock);
  return YS_OK;
}

uint64_t ys_table_cache_budget(char *dir, size_t n)
{
  pthread_mutex_lock(&g_lock);
  if (dir && n > 0)
    snprintf(dir, n, "%s", g_on ? g_dir : "");
  const uint64_t cap = g_on ? g_cap : 0;
  pthread_mutex_unlock(&g_lock);
  return cap;
}

/* ---- the key ---- */

typedef struct kc_buf {
  unsigned char *p;
  size_t n, cap;
  int bad;
} kc_buf;

static void kb_put(kc_buf *b, const void *v, size_t n)
{
  if (b->bad)
    return;
  if (b->n + n > b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 4096;
    while (cap < b->n + n)
      cap *= 2;
    unsigned char *q = realloc(b->p, cap);
    if (!q) {
      b->bad = 1;
      return;
    }
    b->p = q;
    b->cap = cap;
  }
  memcpy(b->p + b->n, v, n);
  b->n += n;
}

static void kb_u64(kc_buf *b, uint64_t v)
{
  kb_put(b, &v, sizeof(v));
}

static void kb_f64(kc_buf *b, double v)
{
  kb_put(b, &v, sizeof(v));
}

/* The file holding this code: any rebuild of the library changes its
 * identity, and with it every key (a chunk's bits depend on the code). */
static int binary_identity(kc_buf *b)
{
  Dl_info info;
  struct link_map *lm = NULL;
  struct stat sb;
  if (dladdr1((void *)&ys__kcache_open, &info, (void **)&lm, RTLD_DL_LINKMAP) == 0 || lm == NULL ||
      lm->l_name == NULL)
    return -1;
  /* The main program (libcore linked statically) has no name of its own
   * in the link map; a library is named by its absolute path (a relative
   * one would change with the working folder: refused). */
  const char *file = lm->l_name[0] == '\0' ? "/proc/self/exe" : lm->l_name;
  if (file[0] != '/' || stat(file, &sb) != 0)
    return -1;
  kb_u64(b, (uint64_t)sb.st_dev);
  kb_u64(b, (uint64_t)sb.st_ino);
  kb_u64(b, (uint64_t)sb.st_size);
  kb_u64(b, (uint64_t)sb.st_mtim.tv_sec);
  kb_u64(b, (uint64_t)sb.st_mtim.tv_nsec);
  return 0;
}

/* The SHA-256 of the unified closure's table, once per process. */
static int umm_digest(unsigned char out[32])
{
  static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
  static unsigned char dg[32];
  static int have;
  pthread_mutex_lock(&lock);
  int rc = 0;
  if (!have) {
    const ys__umm_table *u = ys__kclosure_table(YS_MOMENTUM_UNIFIED);
    const size_t n = (size_t)(YS__UMM_NT + 1) * (YS__UMM_NS + 1) * sizeof(double);
    EVP_MD_CTX *ctx = EVP_MD_CTX_new();
    unsigned int len = 0;
    rc = -1;
    if (u && ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), NULL) &&
        EVP_DigestUpdate(ctx, &u->inv_dt, sizeof(u->inv_dt)) && EVP_DigestUpdate(ctx, u->d, n) &&
        EVP_DigestUpdate(ctx, u->dd, n) && EVP_DigestUpdate(ctx, u->ds, n) &&
        EVP_DigestUpdate(ctx, u->dts, n) && EVP_DigestFinal_ex(ctx, dg, &len) && len == 32) {
      have = 1;
      rc = 0;
    }
    EVP_MD_CTX_free(ctx);
  }
  if (rc == 0)
    memcpy(out, dg, 32);
  pthread_mutex_unlock(&lock);
  return rc;
}

/* The SHA-256 of the stations' polar lookup tables (the same at every
 * pitch: once per rotor, not per slot). @retval 0, -1 */
static int polars_digest(const ys__kstation *st, size_t n_st, unsigned char out[32])
{
  EVP_MD_CTX *ctx = EVP_MD_CTX_new();
  int ok = ctx && EVP_DigestInit_ex(ctx, EVP_sha256(), NULL);
  for (size_t j = 0; j < n_st && ok; j++) {
    const ys__kpolar *p = st[j].pol;
    const int32_t ints[3] = {p->n, p->n_bins, p->scan};
    const double lims[3] = {p->a0, p->a1, p->inv_h};
    const size_t nb = (size_t)p->n_bins + 1;
    ok = p->split && p->coef && EVP_DigestUpdate(ctx, ints, sizeof(ints)) &&
         EVP_DigestUpdate(ctx, lims, sizeof(lims)) &&
         EVP_DigestUpdate(ctx, p->split, nb * sizeof(double)) &&
         EVP_DigestUpdate(ctx, p->coef, 8 * nb * sizeof(double));
  }
  unsigned int len = 0;
  ok = ok && EVP_DigestFinal_ex(ctx, out, &len) && len == 32;
  EVP_MD_CTX_free(ctx);
  return ok ? 0 : -1;
}

static int make_key(const ys__kstation *st, size_t n_st, const ys__kcfg *cfg, int family,
                    const unsigned char polars[32], unsigned char digest[32])
{
  kc_buf b = {0};
  kb_put(&b, KC_MAGIC, sizeof(KC_MAGIC));
  kb_u64(&b, KC_FORMAT);
  if (binary_identity(&b) != 0) {
    free(b.p);
    return -1;
  }
  const double one = 1.0;
  kb_put(&b, &one, sizeof(one)); /* the byte order */
  /* the floating-point environment the nodes are computed in (rounding;
   * on x86 also flush-to-zero and denormals-are-zero) */
  kb_u64(&b, (uint64_t)fegetround());
#if defined(__SSE__) || defined(__x86_64__)
  kb_u64(&b, (uint64_t)(_mm_getcsr() & ~0x3fu)); /* the control bits, not the flags */
#endif
  /* the unified closure's own table (built at run time with GSL and
   * libm, which the binary's identity does not cover) */
  if (cfg->momentum == YS_MOMENTUM_UNIFIED) {
    unsigned char ud[32];
    if (umm_digest(ud) != 0) {
      free(b.p);
      return -1;
    }
    kb_put(&b, ud, sizeof(ud));
  }
  kb_u64(&b, YS__KTABLE_N);
  kb_u64(&b, YS__KCHUNK);
  kb_u64(&b, YS__KSKEW_N);
  kb_u64(&b, (uint64_t)family);
  kb_u64(&b, (uint64_t)cfg->drag);
  kb_u64(&b, (uint64_t)cfg->tangential);
  kb_u64(&b, (uint64_t)cfg->tip_loss);
  kb_u64(&b, (uint64_t)cfg->hub_loss);
  kb_u64(&b, (uint64_t)cfg->momentum);
  kb_u64(&b, (uint64_t)n_st);
  for (size_t j = 0; j < n_st; j++) {
    kb_f64(&b, st[j].psi);
    kb_f64(&b, st[j].sigma);
    kb_f64(&b, st[j].f_tip);
    kb_f64(&b, st[j].f_hub);
  }
  kb_put(&b, polars, 32);
  unsigned int len = 0;
  const int ok = !b.bad && EVP_Digest(b.p, b.n, digest, &len, EVP_sha256(), NULL) && len == 32;
  free(b.p);
  return ok ? 0 : -1;
}

/* ---- the files ----
 *
 * A slot's file: a header page; the marks, one 64-bit word per (table,
 * chunk), 0 until the chunk is written, then its checksum (with the low bit
 * set), allocated when the file is made; then one block per station of the
 * arrays the kernels read, phi, dphi (dphis, dsu: a family's) and ok, each
 * of YS__KSKEW_N + 1 (a family) or 1 tables of 2 YS__KTABLE_N + 1 nodes,
 * each array on pages of its own. The blocks are sparse: a page exists once
 * a process has allocated it (fallocate) to write a chunk there. */

typedef struct kc_header {
  char magic[8];
  uint32_t format, family;
  uint64_t n_station, per, chunks, nn, kchunk, marks_bytes, block_bytes;
  unsigned char digest[32];
  uint64_t check; /* FNV-1a of the bytes above */
} kc_header;

typedef struct kc_budget {
  uint64_t magic;
  _Atomic uint64_t used; /* bytes of the folder's files, counted by pages */
} kc_budget;

/* A page's state in this process: not looked at, known allocated in the
 * file (shared), or replaced in this process by a private page (the file
 * could not take it). */
enum { KP_UNKNOWN = 0, KP_SHARED = 1, KP_PRIVATE = 2 };

struct ys__kcache {
  int fd;
  int family;
  size_t n_station, per, n_tables;
  size_t marks_bytes, block_bytes, a8, a1; /* a8, a1: bytes of a double and of the ok array */
  unsigned char *map;                      /* the whole file, shared */
  size_t map_bytes;
  _Atomic uint64_t *marks;
  unsigned char *data;     /* the first station's block */
  unsigned char *pstate;   /* KP_* per page of the blocks */
  pthread_mutex_t pg_lock; /* guards pstate */
  uint64_t seed;           /* the digest's first 8 bytes: every checksum starts there */
  int tmpfs;               /* the file is on tmpfs (residency says allocation) */
  /* Held for reading while a chunk is written in shared pages, for
   * writing while the blocks are replaced by private memory (once: then
   * `private_mode`, and the slot neither reads nor writes the file). */
  pthread_rwlock_t build_lock;
  _Atomic int private_mode;
  kc_budget *budget;
  uint64_t cap;
};

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
  const unsigned char *c = p;
  for (size_t i = 0; i < n; i++)
    h = (h ^ c[i]) * 1099511628211ULL;
  return h;
}

static size_t round_page(size_t n)
{
  return (n + KC_PAGE - 1) & ~(size_t)(KC_PAGE - 1);
}

static void layout(int family, size_t n_station, size_t *per, size_t *marks, size_t *block,
                   size_t *a8, size_t *a1)
{
  *per = family ? (size_t)YS__KSKEW_N + 1 : 1;
  const size_t len = *per * (size_t)KC_NN;
  *a8 = round_page(len * sizeof(double));
  *a1 = round_page(len);
  *block = (family ? 4 : 2) * *a8 + *a1;
  *marks = round_page(n_station * *per * (size_t)KC_CHUNKS * sizeof(uint64_t));
}

static void header_fill(kc_header *h, int family, size_t n_station, const unsigned char dg[32])
{
  memset(h, 0, sizeof(*h));
  size_t per, marks, block, a8, a1;
  layout(family, n_station, &per, &marks, &block, &a8, &a1);
  memcpy(h->magic, KC_MAGIC, sizeof(KC_MAGIC));
  h->format = KC_FORMAT;
  h->family = (uint32_t)family;
  h->n_station = n_station;
  h->per = per;
  h->chunks = (uint64_t)KC_CHUNKS;
  h->nn = (uint64_t)KC_NN;
  h->kchunk = YS__KCHUNK;
  h->marks_bytes = marks;
  h->block_bytes = block;
  memcpy(h->digest, dg, 32);
  h->check = fnv(14695981039346656037ULL, h, offsetof(kc_header, check));
}

static int64_t file_bytes(const kc_header *h)
{
  return (int64_t)KC_HEADER + (int64_t)h->marks_bytes + (int64_t)(h->n_station * h->block_bytes);
}

/* Whether fd is a regular file of this user that no one else can use. */
static int ours(int fd, struct stat *sb)
{
  return fstat(fd, sb) == 0 && S_ISREG(sb->st_mode) && sb->st_uid == geteuid() &&
         (sb->st_mode & 077) == 0;
}

/* The folder's budget file (its one page written when made, so that the
 * mapping never faults on a full file system; a damaged one is replaced). */
static kc_budget *budget_map(int dfd, int *fd_out)
{
  for (int attempt = 0; attempt < 2; attempt++) {
    int fd = openat(dfd, "budget", O_RDWR | O_CLOEXEC | O_NOFOLLOW);
    struct stat sb;
    uint64_t mag = 0;
    if (fd >= 0 && ours(fd, &sb) && sb.st_size == KC_PAGE &&
        pread(fd, &mag, sizeof(mag), 0) == (ssize_t)sizeof(mag) && mag == KC_BUDGET_MAG) {
      void *m = mmap(NULL, KC_PAGE, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
      if (m == MAP_FAILED) {
        close(fd);
        return NULL;
      }
      *fd_out = fd;
      return m;
    }
    if (fd >= 0)
      close(fd);
    if (fd < 0 && errno != ENOENT && errno != ELOOP)
      return NULL;
    /* missing or not ours: a new one, renamed over (its counter is
     * recounted from the files at the next open) */
    char tmp[64];
    static _Atomic unsigned bseq;
    snprintf(tmp, sizeof(tmp), ".budget.%ld.%u", (long)getpid(), atomic_fetch_add(&bseq, 1));
    const int t = openat(dfd, tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (t < 0)
      return NULL;
    unsigned char page[KC_PAGE];
    memset(page, 0, sizeof(page));
    mag = KC_BUDGET_MAG;
    memcpy(page, &mag, sizeof(mag));
    const int w = pwrite(t, page, sizeof(page), 0) == (ssize_t)sizeof(page);
    close(t);
    if (!w || renameat(dfd, tmp, dfd, "budget") != 0) {
      unlinkat(dfd, tmp, 0);
      return NULL;
    }
  }
  return NULL;
}

typedef struct kc_entry {
  char name[256]; /* a dirent's d_name */
  int64_t mtime_ns;
  uint64_t bytes;
} kc_entry;

static int entry_cmp(const void *a, const void *b)
{
  const kc_entry *x = a, *y = b;
  return x->mtime_ns < y->mtime_ns ? -1 : x->mtime_ns > y->mtime_ns ? 1 : strcmp(x->name, y->name);
}

static int is_cache_name(const char *n)
{
  const size_t l = strlen(n);
  return l == 35 && strcmp(n + 32, ".kt") == 0 && strspn(n, "0123456789abcdef") == 32;
}

/* Under the budget file's lock: the folder's usage counted from its
 * files, and the least recently used files that no process has open (a
 * process holds a shared flock on every slot file it uses) removed while
 * the usage is above three quarters of the cap, down to half of it.
 * Left-over temporary files older than a minute go too. */
static void budget_sweep(int dfd, kc_budget *bg, uint64_t cap, const char *keep)
{
  const int d2 = dup(dfd);
  DIR *d = d2 >= 0 ? fdopendir(d2) : NULL;
  if (!d) {
    if (d2 >= 0)
      close(d2);
    return;
  }
  rewinddir(d);
  kc_entry *v = NULL;
  size_t n = 0, cap_v = 0;
  uint64_t used = KC_PAGE;
  const time_t now = time(NULL);
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    struct stat sb;
    if (strncmp(e->d_name, ".tmp.", 5) == 0 || strncmp(e->d_name, ".budget.", 8) == 0) {
      if (fstatat(dfd, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(sb.st_mode) &&
          now - sb.st_mtime > 60)
        unlinkat(dfd, e->d_name, 0);
      continue;
    }
    if (!is_cache_name(e->d_name) || fstatat(dfd, e->d_name, &sb, AT_SYMLINK_NOFOLLOW) != 0 ||
        !S_ISREG(sb.st_mode))
      continue;
    const uint64_t bytes = (uint64_t)sb.st_blocks * 512u;
    used += bytes;
    if (n == cap_v) {
      const size_t nc = cap_v ? 2 * cap_v : 64;
      kc_entry *q = realloc(v, nc * sizeof(*v));
      if (!q)
        continue;
      v = q;
      cap_v = nc;
    }
    snprintf(v[n].name, sizeof(v[n].name), "%s", e->d_name);
    v[n].mtime_ns = (int64_t)sb.st_mtim.tv_sec * 1000000000 + sb.st_mtim.tv_nsec;
    v[n].bytes = bytes;
    n++;
  }
  if (used > cap / 4 * 3 && n > 0) {
    qsort(v, n, sizeof(*v), entry_cmp);
    for (size_t i = 0; i < n && used > cap / 2; i++) {
      if (strcmp(v[i].name, keep) == 0)
        continue; /* the one being opened */
      const int fd = openat(dfd, v[i].name, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
      if (fd < 0)
        continue;
      /* in use (a shared lock): kept, and counted */
      if (flock(fd, LOCK_EX | LOCK_NB) == 0 && unlinkat(dfd, v[i].name, 0) == 0) {
        used -= v[i].bytes;
        atomic_fetch_add_explicit(&s_evicted, 1, memory_order_relaxed);
      }
      close(fd);
    }
  }
  closedir(d);
  free(v);
  atomic_store(&bg->used, used);
}

/* Opens `name` when it is our file: a regular file of this user, only
 * its, of the size and header of this key, and takes a shared flock on it
 * (in use: the sweep leaves it). @retval fd, -1 missing, -2 there but not
 * ours, -4 being removed (try again), -5 no room for its marks */
static int open_ours(int dfd, const char *name, const kc_header *want, int64_t size)
{
  const int fd = openat(dfd, name, O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0)
    return errno == ENOENT ? -1 : -2;
  struct stat sb;
  kc_header h;
  if (!ours(fd, &sb) || sb.st_size != size || pread(fd, &h, sizeof(h), 0) != (ssize_t)sizeof(h) ||
      memcmp(&h, want, sizeof(h)) != 0) {
    close(fd);
    return -2;
  }
  /* A sweep may have removed it between our open and our lock: then it
   * is no longer the folder's (and not counted): look again. */
  if (flock(fd, LOCK_SH | LOCK_NB) != 0 || fstat(fd, &sb) != 0 || sb.st_nlink == 0) {
    close(fd);
    return -4;
  }
  /* the marks' pages exist (a damaged file could have holes there, which
   * the atomics would fault on): allocated again, a no-op when they are */
  if (fallocate(fd, 0, 0, (off_t)(KC_HEADER + want->marks_bytes)) != 0) {
    close(fd);
    return -5;
  }
  return fd;
}

/* A new file of the key at a temporary name, its header and marks
 * allocated and written, then linked (or renamed, over a file that is not
 * ours) to `name`: no reader ever sees a file without them.
 * @retval fd (with its shared flock), -1 another process placed one first
 *         (open that), -3 no room */
static int create_file(int dfd, const char *name, const kc_header *h, int64_t size, int replace,
                       kc_budget *bg, uint64_t cap)
{
  char tmp[64];
  static _Atomic unsigned seq;
  snprintf(tmp, sizeof(tmp), ".tmp.%ld.%u", (long)getpid(), atomic_fetch_add(&seq, 1));
  const uint64_t need = KC_HEADER + h->marks_bytes;
  if (atomic_fetch_add(&bg->used, need) + need > cap) {
    atomic_fetch_sub(&bg->used, need);
    return -3;
  }
  int fd = openat(dfd, tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    atomic_fetch_sub(&bg->used, need);
    return -3;
  }
  unsigned char page[KC_HEADER];
  memset(page, 0, sizeof(page));
  memcpy(page, h, sizeof(*h));
  /* the marks' pages exist before anyone maps them: their atomics never
   * fault on a full file system */
  if (ftruncate(fd, size) != 0 || fallocate(fd, 0, 0, (off_t)need) != 0 ||
      pwrite(fd, page, sizeof(page), 0) != (ssize_t)sizeof(page) ||
      flock(fd, LOCK_SH | LOCK_NB) != 0) {
    close(fd);
    unlinkat(dfd, tmp, 0);
    atomic_fetch_sub(&bg->used, need);
    return -3;
  }
  int placed;
  if (replace) {
    placed = renameat(dfd, tmp, dfd, name) == 0;
    if (placed)
      atomic_fetch_add_explicit(&s_replaced, 1, memory_order_relaxed);
    else
      unlinkat(dfd, tmp, 0);
  } else {
    placed = linkat(dfd, tmp, dfd, name, 0) == 0;
    unlinkat(dfd, tmp, 0);
  }
  if (!placed) {
    close(fd);
    atomic_fetch_sub(&bg->used, need);
    return -1;
  }
  return fd;
}

ys__kcache *ys__kcache_open(const ys__kstation *st, size_t n_station, const ys__kcfg *cfg,
                            int family, ys__kpolar_key *polars)
{
  pthread_mutex_lock(&g_lock);
  const int on = g_on;
  const uint64_t cap = g_cap;
  const int dfd = on && g_dirfd >= 0 ? fcntl(g_dirfd, F_DUPFD_CLOEXEC, 0) : -1;
  pthread_mutex_unlock(&g_lock);
  if (!on || n_station == 0) {
    if (dfd >= 0)
      close(dfd);
    return NULL;
  }
  unsigned char dg[32];
  ys__kcache *c = NULL;
  int bfd = -1, fd = -1, locked = 0;
  kc_budget *bg = NULL;
  if (dfd >= 0 && polars->state == 0)
    polars->state = polars_digest(st, n_station, polars->d) == 0 ? 1 : -1;
  if (dfd < 0 || polars->state != 1 || make_key(st, n_station, cfg, family, polars->d, dg) != 0 ||
      (bg = budget_map(dfd, &bfd)) == NULL)
    goto refused;
  kc_header h;
  header_fill(&h, family, n_station, dg);
  const int64_t size = file_bytes(&h);
  char name[40];
  for (int i = 0; i < 16; i++)
    snprintf(name + 2 * i, 3, "%02x", dg[i]);
  snprintf(name + 32, sizeof(name) - 32, ".kt");
  /* Under the budget's lock, if it can be had within about 0.2 s (a
   * stopped process holding it must not stop us): the file marked used
   * now (the budget's order), the folder counted and swept, and the file
   * opened or made, so that two processes do not both replace a foreign
   * one. */
  for (int i = 0; i < 200 && !locked; i++) {
    locked = flock(bfd, LOCK_EX | LOCK_NB) == 0;
    if (!locked) {
      const struct timespec ts = {0, 1000000};
      nanosleep(&ts, NULL);
    }
  }
  if (locked) {
    const int old = openat(dfd, name, O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (old >= 0) {
      (void)futimens(old, NULL);
      close(old);
    }
    budget_sweep(dfd, bg, cap, name);
  }
  for (int attempt = 0; attempt < 4 && fd < 0; attempt++) {
    fd = open_ours(dfd, name, &h, size);
    if (fd == -1)
      fd = create_file(dfd, name, &h, size, 0, bg, cap);
    else if (fd == -2)
      fd = create_file(dfd, name, &h, size, 1, bg, cap);
    if (fd == -3 || fd == -5) {
      atomic_fetch_add_explicit(&s_full, 1, memory_order_relaxed);
      break;
    }
  }
  if (locked)
    flock(bfd, LOCK_UN);
  if (fd < 0)
    goto refused;
  c = calloc(1, sizeof(*c));
  if (!c)
    goto refused;
  c->fd = fd;
  c->family = family;
  c->n_station = n_station;
  layout(family, n_station, &c->per, &c->marks_bytes, &c->block_bytes, &c->a8, &c->a1);
  c->n_tables = n_station * c->per;
  c->map_bytes = (size_t)size;
  void *m = mmap(NULL, c->map_bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const size_t n_pages = n_station * c->block_bytes / KC_PAGE;
  c->pstate = calloc(n_pages, 1);
  pthread_rwlockattr_t ra;
  int rw = pthread_rwlockattr_init(&ra) == 0;
  if (rw) {
    pthread_rwlockattr_setkind_np(&ra, PTHREAD_RWLOCK_PREFER_WRITER_NONRECURSIVE_NP);
    rw = pthread_rwlock_init(&c->build_lock, &ra) == 0;
    pthread_rwlockattr_destroy(&ra);
  }
  const int mx = pthread_mutex_init(&c->pg_lock, NULL) == 0;
  if (m == MAP_FAILED || c->pstate == NULL || !rw || !mx) {
    if (m != MAP_FAILED)
      munmap(m, c->map_bytes);
    if (rw)
      pthread_rwlock_destroy(&c->build_lock);
    if (mx)
      pthread_mutex_destroy(&c->pg_lock);
    free(c->pstate);
    free(c);
    c = NULL;
    goto refused;
  }
  struct statfs fs;
  c->tmpfs = fstatfs(fd, &fs) == 0 && fs.f_type == 0x01021994 /* TMPFS_MAGIC */;
  c->map = m;
  c->marks = (_Atomic uint64_t *)(void *)(c->map + KC_HEADER);
  c->data = c->map + KC_HEADER + c->marks_bytes;
  atomic_init(&c->private_mode, 0);
  memcpy(&c->seed, dg, sizeof(c->seed));
  c->budget = bg;
  c->cap = cap;
  close(bfd);
  close(dfd);
  atomic_fetch_add_explicit(&s_files, 1, memory_order_relaxed);
  return c;
refused:
  if (fd >= 0)
    close(fd);
  if (bg)
    munmap(bg, KC_PAGE);
  if (bfd >= 0)
    close(bfd);
  if (dfd >= 0)
    close(dfd);
  atomic_fetch_add_explicit(&s_refused, 1, memory_order_relaxed);
  return NULL;
}

void ys__kcache_close(ys__kcache *c)
{
  if (!c)
    return;
  munmap(c->map, c->map_bytes);
  close(c->fd); /* and with it the flock and any claim */
  munmap(c->budget, KC_PAGE);
  pthread_rwlock_destroy(&c->build_lock);
  pthread_mutex_destroy(&c->pg_lock);
  free(c->pstate);
  free(c);
}

void ys__kcache_arrays(const ys__kcache *c, size_t station, double **phi, double **dphi,
                       double **dphis, double **dsu, uint8_t **ok)
{
  unsigned char *b = c->data + station * c->block_bytes;
  *phi = (double *)(void *)b;
  *dphi = (double *)(void *)(b + c->a8);
  if (dphis)
    *dphis = c->family ? (double *)(void *)(b + 2 * c->a8) : NULL;
  if (dsu)
    *dsu = c->family ? (double *)(void *)(b + 3 * c->a8) : NULL;
  *ok = b + (c->family ? 4 : 2) * c->a8;
}

/* ---- chunks ---- */

/* The byte ranges of a chunk: its nodes in each array of its station's
 * block (offsets from c->data). A range can cross a page (a family's skew
 * nodes are not page-aligned). */
static int chunk_ranges(const ys__kcache *c, size_t table, int32_t c0, int32_t cnt, size_t *off,
                        size_t *len)
{
  const size_t station = table / c->per, node = table % c->per;
  const size_t at = node * (size_t)KC_NN + (size_t)c0;
  const size_t b = station * c->block_bytes;
  const int n8 = c->family ? 4 : 2;
  for (int i = 0; i < n8; i++) {
    off[i] = b + (size_t)i * c->a8 + at * sizeof(double);
    len[i] = (size_t)cnt * sizeof(double);
  }
  off[n8] = b + (size_t)n8 * c->a8 + at;
  len[n8] = (size_t)cnt;
  return n8 + 1;
}

/* The chunk's checksum, with the low bit set (a mark is never 0). */
static uint64_t chunk_sum(const ys__kcache *c, size_t table, int32_t chunk, int32_t cnt,
                          const size_t *off, const size_t *len, int n)
{
  uint64_t h =
      c->seed ^ ((uint64_t)table * 0x9e3779b97f4a7c15ULL) ^ ((uint64_t)chunk << 40) ^ (uint64_t)cnt;
  for (int r = 0; r < n; r++) {
    const unsigned char *p = c->data + off[r];
    size_t i = 0;
    for (; i + 8 <= len[r]; i += 8) {
      uint64_t w;
      memcpy(&w, p + i, 8);
      h = (h ^ w) * 0xff51afd7ed558ccdULL;
      h ^= h >> 32;
    }
    for (; i < len[r]; i++)
      h = (h ^ p[i]) * 0xc4ceb9fe1a85ec53ULL;
  }
  h ^= h >> 29;
  return (h * 0xbf58476d1ce4e5b9ULL) | 1u;
}

static int valid(const ys__kcache *c, size_t table, int32_t chunk, int32_t cnt)
{
  return c && table < c->n_tables && chunk >= 0 && chunk < KC_CHUNKS && cnt > 0 &&
         cnt <= YS__KCHUNK && (int64_t)chunk * YS__KCHUNK + cnt <= KC_NN;
}

static size_t rec_index(size_t table, int32_t chunk)
{
  return table * (size_t)KC_CHUNKS + (size_t)chunk;
}

int ys__kcache_check(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt)
{
  if (!valid(c, table, chunk, cnt) || atomic_load(&c->private_mode))
    return 0;
  const uint64_t mark =
      atomic_load_explicit(&c->marks[rec_index(table, chunk)], memory_order_acquire);
  if ((mark & 1) == 0)
    return 0; /* 0, or another builder's claim */
  size_t off[5], len[5];
  const int n = chunk_ranges(c, table, c0, cnt, off, len);
  /* The pages this process has not looked at yet are mapped for reading
   * first: a marked chunk's pages exist (its writer allocated them before
   * writing), but a damaged mark could name holes, and a read fault on a
   * hole of a full tmpfs is a SIGBUS where MADV_POPULATE_READ reports an
   * error. Once the pages are known, privatize_all copies them, so the
   * bytes read below stay what they are if the slot goes private. */
  pthread_mutex_lock(&c->pg_lock);
  int ok_pages = !atomic_load(&c->private_mode);
  for (int r = 0; r < n && ok_pages; r++)
    for (size_t pg = off[r] / KC_PAGE; pg <= (off[r] + len[r] - 1) / KC_PAGE && ok_pages; pg++) {
      if (c->pstate[pg] == KP_SHARED)
        continue;
      if (c->pstate[pg] == KP_UNKNOWN &&
          madvise(c->data + pg * KC_PAGE, KC_PAGE, 22 /* MADV_POPULATE_READ */) == 0)
        c->pstate[pg] = KP_SHARED;
      else
        ok_pages = 0;
    }
  pthread_mutex_unlock(&c->pg_lock);
  if (!ok_pages)
    return 0;
  if (chunk_sum(c, table, chunk, cnt, off, len, n) != mark)
    return -1;
  /* ok is 0/1 at every node: anything else is not ours */
  const unsigned char *ok = c->data + off[n - 1];
  for (int32_t i = 0; i < cnt; i++)
    if (ok[i] > 1)
      return -1;
  atomic_fetch_add_explicit(&s_read, 1, memory_order_relaxed);
  return 1;
}

void ys__kcache_count_rejected(void)
{
  atomic_fetch_add_explicit(&s_rejected, 1, memory_order_relaxed);
}

/* The file cannot take more pages (its file system or the budget is
 * full): the slot's blocks become this process's own memory, once, in
 * one piece. A private copy of the pages the process uses (those it wrote
 * or read: the others it never looked at) is made aside, then mremap'ed
 * over the blocks, which replaces them atomically for the threads reading
 * them (the same bytes before and after); no chunk is being written
 * meanwhile (the build lock). From then on the slot is built in the
 * process as without the cache. @retval 0, -1 (out of memory) */
static int privatize_all(ys__kcache *c)
{
  pthread_rwlock_wrlock(&c->build_lock);
  int rc = 0;
  if (!atomic_load(&c->private_mode)) {
    const size_t bytes = c->n_station * c->block_bytes;
    unsigned char *p = mmap(NULL, bytes, PROT_READ | PROT_WRITE,
                            MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) {
      rc = -1;
    } else {
      pthread_mutex_lock(&c->pg_lock);
      const size_t n_pages = bytes / KC_PAGE;
      for (size_t pg = 0; pg < n_pages; pg++)
        if (c->pstate[pg] == KP_SHARED)
          memcpy(p + pg * KC_PAGE, c->data + pg * KC_PAGE, KC_PAGE);
      if (mremap(p, bytes, bytes, MREMAP_MAYMOVE | MREMAP_FIXED, c->data) == MAP_FAILED) {
        munmap(p, bytes);
        /* a late failure can leave the range unmapped: the file mapped
         * there again (the same bytes) */
        const off_t at = (off_t)(KC_HEADER + c->marks_bytes);
        (void)mmap(c->data, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_FIXED, c->fd, at);
        rc = -1;
      } else {
        memset(c->pstate, KP_PRIVATE, n_pages);
        atomic_store(&c->private_mode, 1);
        atomic_fetch_add_explicit(&s_privatized, 1, memory_order_relaxed);
        (void)flock(c->fd, LOCK_UN); /* no longer used: the sweep may remove it */
      }
      pthread_mutex_unlock(&c->pg_lock);
    }
  }
  pthread_rwlock_unlock(&c->build_lock);
  return rc;
}

int ys__kcache_prepare(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt)
{
  if (!valid(c, table, chunk, cnt))
    return -1;
  if (atomic_load(&c->private_mode))
    return 0;
  size_t off[5], len[5];
  const int n = chunk_ranges(c, table, c0, cnt, off, len);
  pthread_rwlock_rdlock(&c->build_lock);
  if (atomic_load(&c->private_mode)) {
    pthread_rwlock_unlock(&c->build_lock);
    return 0;
  }
  int fail = 0;
  pthread_mutex_lock(&c->pg_lock);
  for (int r = 0; r < n && !fail; r++)
    for (size_t pg = off[r] / KC_PAGE; pg <= (off[r] + len[r] - 1) / KC_PAGE; pg++) {
      if (c->pstate[pg] == KP_SHARED || fail)
        continue;
      /* Allocated within the budget (a no-op where another process did;
       * counted only when not resident on tmpfs, where residency is
       * allocation, and always elsewhere: on the safe side). */
      const off_t foff = (off_t)(KC_HEADER + c->marks_bytes + pg * KC_PAGE);
      unsigned char vec = 0;
      const uint64_t need =
          c->tmpfs && mincore(c->data + pg * KC_PAGE, KC_PAGE, &vec) == 0 && (vec & 1) ? 0
                                                                                       : KC_PAGE;
      if (atomic_fetch_add(&c->budget->used, need) + need <= c->cap &&
          fallocate(c->fd, 0, foff, KC_PAGE) == 0) {
        c->pstate[pg] = KP_SHARED;
      } else {
        atomic_fetch_sub(&c->budget->used, need);
        fail = 1;
      }
    }
  pthread_mutex_unlock(&c->pg_lock);
  if (!fail)
    return 1; /* holding the build lock: ys__kcache_built */
  pthread_rwlock_unlock(&c->build_lock);
  atomic_fetch_add_explicit(&s_full, 1, memory_order_relaxed);
  return privatize_all(c) == 0 ? 0 : -1;
}

void ys__kcache_prepare_range(ys__kcache *c, size_t table, int32_t c_first, int32_t c_last)
{
  if (!c || table >= c->n_tables || c_first < 0 || c_last < c_first || c_last >= KC_CHUNKS ||
      atomic_load(&c->private_mode))
    return;
  const int32_t a = c_first * YS__KCHUNK;
  const int32_t b = (c_last + 1) * YS__KCHUNK < KC_NN ? (c_last + 1) * YS__KCHUNK : (int32_t)KC_NN;
  size_t off[5], len[5];
  const int n = chunk_ranges(c, table, a, b - a, off, len);
  pthread_mutex_lock(&c->pg_lock);
  for (int r = 0; r < n && !atomic_load(&c->private_mode); r++) {
    const size_t p0 = off[r] / KC_PAGE, p1 = (off[r] + len[r] - 1) / KC_PAGE;
    size_t unknown = 0;
    for (size_t p = p0; p <= p1; p++)
      unknown += c->pstate[p] == KP_UNKNOWN;
    if (unknown == 0)
      continue;
    /* The pages not in the file yet, for the budget: on tmpfs a page is
     * resident exactly when allocated (unless swapped out: then counted
     * again, on the safe side); elsewhere a hole can be resident (the
     * zeros of a read or of readahead), so every page not known is
     * counted. */
    unsigned char vec[64];
    size_t fresh = 0;
    const size_t np = p1 - p0 + 1;
    if (c->tmpfs && np <= sizeof(vec) && mincore(c->data + p0 * KC_PAGE, np * KC_PAGE, vec) == 0) {
      for (size_t i = 0; i < np; i++)
        fresh += c->pstate[p0 + i] == KP_UNKNOWN && !(vec[i] & 1);
    } else {
      fresh = unknown;
    }
    const uint64_t need = (uint64_t)fresh * KC_PAGE;
    if (atomic_fetch_add(&c->budget->used, need) + need > c->cap) {
      atomic_fetch_sub(&c->budget->used, need);
      continue; /* each chunk's own preparation decides */
    }
    /* Allocated and mapped in one call; a full file system makes it fail
     * with an error (never SIGBUS). Where it fails (or the kernel has no
     * MADV_POPULATE_WRITE, Linux < 5.14), each chunk's own preparation
     * takes the pages one by one. */
    if (madvise(c->data + p0 * KC_PAGE, np * KC_PAGE, 23 /* MADV_POPULATE_WRITE */) == 0) {
      for (size_t p = p0; p <= p1; p++)
        if (c->pstate[p] == KP_UNKNOWN)
          c->pstate[p] = KP_SHARED;
    } else {
      atomic_fetch_sub(&c->budget->used, need);
    }
  }
  pthread_mutex_unlock(&c->pg_lock);
}

void ys__kcache_built(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt,
                      int shared)
{
  if (shared != 1 || !valid(c, table, chunk, cnt))
    return;
  size_t off[5], len[5];
  const int n = chunk_ranges(c, table, c0, cnt, off, len);
  const uint64_t sum = chunk_sum(c, table, chunk, cnt, off, len, n);
  atomic_store_explicit(&c->marks[rec_index(table, chunk)], sum, memory_order_release);
  pthread_rwlock_unlock(&c->build_lock);
  atomic_fetch_add_explicit(&s_written, 1, memory_order_relaxed);
}

/* A claim is a mark that is even and not 0: the claimant's pid (times 2)
 * and the CLOCK_MONOTONIC second it claimed at (times 2^32). A builder
 * takes a chunk's mark from 0 to its claim, and its checksum (odd)
 * replaces the claim when it is written. A claim whose pid is gone, or
 * older than KC_CLAIM_S (a chunk takes tens of microseconds: its builder
 * died with the pid reused, or is stopped), is taken over. */
#define KC_CLAIM_S 2

static uint64_t claim_word(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ((uint64_t)(uint32_t)ts.tv_sec << 32) |
         ((uint64_t)((uint32_t)getpid() & 0x7fffffffu) << 1);
}

static int claim_stale(uint64_t m, uint64_t now)
{
  const uint32_t t = (uint32_t)(m >> 32), t_now = (uint32_t)(now >> 32);
  const pid_t pid = (pid_t)((m >> 1) & 0x7fffffffu);
  return (uint32_t)(t_now - t) > KC_CLAIM_S || (kill(pid, 0) != 0 && errno == ESRCH);
}

int ys__kcache_claim(ys__kcache *c, size_t table, int32_t chunk, int wait, uint64_t *token)
{
  if (!c || table >= c->n_tables || chunk < 0 || chunk >= KC_CHUNKS ||
      atomic_load(&c->private_mode))
    return -1;
  _Atomic uint64_t *mk = &c->marks[rec_index(table, chunk)];
  /* polled: a chunk takes tens of microseconds to build */
  for (int i = 0; i < 200000; i++) {
    uint64_t m = atomic_load_explicit(mk, memory_order_acquire);
    if (m & 1)
      return 2; /* written meanwhile (or damaged): look again */
    const uint64_t mine = claim_word();
    if (m == 0 || claim_stale(m, mine)) {
      if (atomic_compare_exchange_strong(mk, &m, mine)) {
        *token = mine;
        return 1;
      }
      continue; /* it changed: look again */
    }
    if (!wait) {
      atomic_fetch_add_explicit(&s_deferred, 1, memory_order_relaxed);
      return 0;
    }
    const struct timespec ts = {0, 20000};
    nanosleep(&ts, NULL);
  }
  return -1;
}

void ys__kcache_release(ys__kcache *c, size_t table, int32_t chunk, uint64_t token)
{
  /* back to 0 unless the chunk's checksum replaced the claim */
  if (c && table < c->n_tables && chunk >= 0 && chunk < KC_CHUNKS)
    atomic_compare_exchange_strong(&c->marks[rec_index(table, chunk)], &token, 0);
}
