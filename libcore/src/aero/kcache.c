/* kcache.c: the host-shared store of the sector BEM's root-table chunks
 * (ys__kcache.h; docs/performance.md, "Root tables shared by a host's
 * workers").
 *
 * A slot's file: a header page, then one record per (table, chunk) at a
 * fixed stride, sparse until written. Records are read and written with
 * pread/pwrite, never through a mapping, so a full file system fails a
 * write with ENOSPC instead of a SIGBUS, and a hole reads as zeros (not
 * built). A record is written payload first and its "built" word last; a
 * reader takes it only when that word, its node count and its checksum
 * (over the file's key, the record's place and the payload) agree. Two
 * processes writing the same record write the same bytes (a chunk's bits
 * depend only on what the key covers), so they need no lock; a writer that
 * dies leaves a record that is not "built", which the next builder writes.
 * The folder's budget is a counter in a small mapped file, fully written
 * when made (its page exists, so its atomics cannot fault). */
#define _GNU_SOURCE
#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <link.h>
#include <openssl/evp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#include "yawsweep/rotor.h"
#include "yawsweep/status.h"
#include "ys__kcache.h"

#define KC_FORMAT      1u
#define KC_HEADER      4096u
#define KC_BUILT       0x21544c42u /* "BLT!" */
#define KC_BUDGET_MAG  0x544547445542594bull
#define KC_MAX_DEFAULT ((uint64_t)1 << 30)
#define KC_NN          ((int64_t)2 * YS__KTABLE_N + 1)
#define KC_CHUNKS      ((KC_NN + YS__KCHUNK - 1) / YS__KCHUNK)
#define KC_PAGE        4096u

static const char KC_MAGIC[8] = {'Y', 'S', 'K', 'T', 'C', 'A', 'C', 'H'};

/* ---- the process's setting and totals ---- */

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static char g_dir[4096];
static uint64_t g_cap;
static int g_on;

static _Atomic uint64_t s_built, s_read, s_written, s_rejected, s_full, s_files, s_replaced,
    s_evicted, s_refused, s_deferred;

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
}

const char *ys_table_cache_default_dir(char *buf, size_t n)
{
  const char *e = getenv("YAWSWEEP_TABLE_CACHE");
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
  struct stat sb;
  if (lstat(dir, &sb) != 0) {
    why_set(why, why_size, "table cache folder '%s': %s", dir, strerror(errno));
    return YS_ERR_IO;
  }
  if (!S_ISDIR(sb.st_mode)) {
    why_set(why, why_size, "table cache folder '%s': %s", dir, "not a directory");
    return YS_ERR_IO;
  }
  if (sb.st_uid != geteuid() || (sb.st_mode & 022) != 0) {
    /* Another user's folder, or one others can write: its files could
     * hold anything, and ours would be theirs to change. */
    why_set(why, why_size, "table cache folder '%s': %s", dir,
            sb.st_uid != geteuid() ? "owned by another user" : "writable by other users");
    return YS_ERR_IO;
  }
  if (access(dir, R_OK | W_OK | X_OK) != 0) {
    why_set(why, why_size, "table cache folder '%s': %s", dir, strerror(errno));
    return YS_ERR_IO;
  }
  uint64_t cap = max_bytes;
  if (cap == 0) {
    struct statvfs vs;
    cap = KC_MAX_DEFAULT;
    if (statvfs(dir, &vs) == 0) {
      const uint64_t quarter = (uint64_t)vs.f_blocks * vs.f_frsize / 4;
      cap = quarter < cap ? quarter : cap;
    }
  }
  pthread_mutex_lock(&g_lock);
  snprintf(g_dir, sizeof(g_dir), "%s", dir);
  g_cap = cap;
  g_on = 1;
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

static int make_key(const ys__kstation *st, size_t n_st, const ys__kcfg *cfg, int family,
                    unsigned char digest[32])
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
    const ys__kstation *s = &st[j];
    const ys__kpolar *p = s->pol;
    kb_f64(&b, s->psi);
    kb_f64(&b, s->sigma);
    kb_f64(&b, s->f_tip);
    kb_f64(&b, s->f_hub);
    kb_u64(&b, (uint64_t)p->n);
    kb_u64(&b, (uint64_t)p->n_bins);
    kb_u64(&b, (uint64_t)p->scan);
    kb_f64(&b, p->a0);
    kb_f64(&b, p->a1);
    kb_f64(&b, p->inv_h);
    const size_t nb = (size_t)p->n_bins + 1;
    if (p->split == NULL || p->coef == NULL) {
      b.bad = 1;
      break;
    }
    kb_put(&b, p->split, nb * sizeof(double));
    kb_put(&b, p->coef, 8 * nb * sizeof(double));
  }
  unsigned int len = 0;
  const int ok = !b.bad && EVP_Digest(b.p, b.n, digest, &len, EVP_sha256(), NULL) && len == 32;
  free(b.p);
  return ok ? 0 : -1;
}

/* ---- the files ---- */

typedef struct kc_header {
  char magic[8];
  uint32_t format, family;
  uint64_t n_tables, chunks, nn, stride, kchunk;
  unsigned char digest[32];
  uint64_t check; /* FNV-1a of the bytes above */
} kc_header;

typedef struct kc_budget {
  uint64_t magic;
  _Atomic uint64_t used; /* bytes of the folder's files, counted by pages */
} kc_budget;

struct ys__kcache {
  int fd;
  int family;
  size_t n_tables;
  size_t stride;
  unsigned char digest[32];
  uint64_t seed; /* the digest's first 8 bytes: every record's checksum starts there */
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

/* A record's checksum: 64-bit words, multiply and xor-shift (a record is a
 * few kilobytes, read once per process per chunk). */
static uint64_t rec_sum(uint64_t seed, size_t table, int32_t chunk, int32_t cnt,
                        const unsigned char *payload, size_t n)
{
  uint64_t h =
      seed ^ ((uint64_t)table * 0x9e3779b97f4a7c15ULL) ^ ((uint64_t)chunk << 40) ^ (uint64_t)cnt;
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w;
    memcpy(&w, payload + i, 8);
    h = (h ^ w) * 0xff51afd7ed558ccdULL;
    h ^= h >> 32;
  }
  for (; i < n; i++)
    h = (h ^ payload[i]) * 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 29;
  return h * 0xbf58476d1ce4e5b9ULL;
}

static size_t payload_bytes(int family, int32_t cnt)
{
  return (size_t)cnt * (family ? 4 : 2) * sizeof(double) + (size_t)cnt;
}

static size_t rec_stride(int family)
{
  const size_t n = 16 + payload_bytes(family, YS__KCHUNK);
  return (n + 63) & ~(size_t)63;
}

static void header_fill(kc_header *h, int family, size_t n_tables, const unsigned char dg[32])
{
  memset(h, 0, sizeof(*h));
  memcpy(h->magic, KC_MAGIC, sizeof(KC_MAGIC));
  h->format = KC_FORMAT;
  h->family = (uint32_t)family;
  h->n_tables = n_tables;
  h->chunks = (uint64_t)KC_CHUNKS;
  h->nn = (uint64_t)KC_NN;
  h->stride = rec_stride(family);
  h->kchunk = YS__KCHUNK;
  memcpy(h->digest, dg, 32);
  h->check = fnv(14695981039346656037ULL, h, offsetof(kc_header, check));
}

static int64_t file_bytes(int family, size_t n_tables)
{
  return (int64_t)KC_HEADER + (int64_t)n_tables * KC_CHUNKS * (int64_t)rec_stride(family);
}

/* The folder's budget file, made when missing (its one page written, so the
 * mapping never faults on a full file system). */
static kc_budget *budget_map(const char *dir, int *fd_out)
{
  char path[4200];
  snprintf(path, sizeof(path), "%s/budget", dir);
  int fd = open(path, O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0 && errno == ENOENT) {
    char tmp[4200];
    snprintf(tmp, sizeof(tmp), "%s/.budget.%ld", dir, (long)getpid());
    const int t = open(tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (t >= 0) {
      unsigned char page[KC_PAGE];
      memset(page, 0, sizeof(page));
      const uint64_t mag = KC_BUDGET_MAG;
      memcpy(page, &mag, sizeof(mag));
      const int w = pwrite(t, page, sizeof(page), 0) == (ssize_t)sizeof(page);
      close(t);
      if (!w || link(tmp, path) != 0) {
        /* another process made it first, or the file system is full */
      }
      unlink(tmp);
    }
    fd = open(path, O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  }
  if (fd < 0)
    return NULL;
  struct stat sb;
  uint64_t mag = 0;
  if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode) || sb.st_size != KC_PAGE ||
      pread(fd, &mag, sizeof(mag), 0) != (ssize_t)sizeof(mag) || mag != KC_BUDGET_MAG) {
    close(fd);
    return NULL;
  }
  void *m = mmap(NULL, KC_PAGE, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (m == MAP_FAILED) {
    close(fd);
    return NULL;
  }
  *fd_out = fd;
  return m;
}

typedef struct kc_entry {
  char name[80];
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
 * files, and the least recently opened files removed (never `keep`) while
 * it is above three quarters of the cap, down to half of it. Left-over
 * temporary files older than a minute go too. */
static void budget_sweep(const char *dir, kc_budget *bg, uint64_t cap, const char *keep)
{
  DIR *d = opendir(dir);
  if (!d)
    return;
  kc_entry *v = NULL;
  size_t n = 0, cap_v = 0;
  uint64_t used = KC_PAGE;
  const time_t now = time(NULL);
  const int dfd = dirfd(d);
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    struct stat sb;
    if (strncmp(e->d_name, ".tmp.", 5) == 0) {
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
        continue;
      if (unlinkat(dfd, v[i].name, 0) == 0) {
        used -= v[i].bytes;
        atomic_fetch_add_explicit(&s_evicted, 1, memory_order_relaxed);
      }
    }
  }
  closedir(d);
  free(v);
  atomic_store(&bg->used, used);
}

/* Opens `path` when it is our file: a regular file of the size and header
 * of this key. @retval fd, -1 missing, -2 there but not ours */
static int open_ours(const char *path, const kc_header *want, int64_t size)
{
  const int fd = open(path, O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0)
    return errno == ENOENT ? -1 : -2;
  struct stat sb;
  kc_header h;
  if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode) || sb.st_size != size ||
      pread(fd, &h, sizeof(h), 0) != (ssize_t)sizeof(h) || memcmp(&h, want, sizeof(h)) != 0) {
    close(fd);
    return -2;
  }
  return fd;
}

/* A new file of the key at a temporary name, then linked (or renamed, over
 * a file that is not ours) to `path`: no reader ever sees a file without
 * its header. @retval fd or -1 */
static int create_file(const char *dir, const char *path, const kc_header *h, int64_t size,
                       int replace)
{
  char tmp[4200];
  static _Atomic unsigned seq;
  snprintf(tmp, sizeof(tmp), "%s/.tmp.%ld.%u", dir, (long)getpid(), atomic_fetch_add(&seq, 1));
  int fd = open(tmp, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    return -1;
  unsigned char page[KC_HEADER];
  memset(page, 0, sizeof(page));
  memcpy(page, h, sizeof(*h));
  if (ftruncate(fd, size) != 0 || pwrite(fd, page, sizeof(page), 0) != (ssize_t)sizeof(page)) {
    close(fd);
    unlink(tmp);
    return -1;
  }
  int placed;
  if (replace) {
    placed = rename(tmp, path) == 0;
    if (placed)
      atomic_fetch_add_explicit(&s_replaced, 1, memory_order_relaxed);
  } else {
    placed = link(tmp, path) == 0;
    unlink(tmp);
  }
  if (!placed) {
    if (replace)
      unlink(tmp);
    close(fd);
    return -1; /* the caller opens the one another process placed */
  }
  return fd;
}

ys__kcache *ys__kcache_open(const ys__kstation *st, size_t n_station, const ys__kcfg *cfg,
                            int family)
{
  char dir[4096];
  pthread_mutex_lock(&g_lock);
  const int on = g_on;
  const uint64_t cap = g_cap;
  snprintf(dir, sizeof(dir), "%s", g_dir);
  pthread_mutex_unlock(&g_lock);
  if (!on || n_station == 0)
    return NULL;
  unsigned char dg[32];
  ys__kcache *c = NULL;
  int bfd = -1;
  kc_budget *bg = NULL;
  if (make_key(st, n_station, cfg, family, dg) != 0 || (bg = budget_map(dir, &bfd)) == NULL)
    goto refused;
  const size_t n_tables = n_station * (family ? (size_t)YS__KSKEW_N + 1 : 1);
  kc_header h;
  header_fill(&h, family, n_tables, dg);
  const int64_t size = file_bytes(family, n_tables);
  char name[40], path[4200];
  for (int i = 0; i < 16; i++)
    snprintf(name + 2 * i, 3, "%02x", dg[i]);
  snprintf(name + 32, sizeof(name) - 32, ".kt");
  snprintf(path, sizeof(path), "%s/%s", dir, name);
  int fd = -1;
  for (int attempt = 0; attempt < 3 && fd < 0; attempt++) {
    fd = open_ours(path, &h, size);
    if (fd == -1)
      fd = create_file(dir, path, &h, size, 0);
    else if (fd == -2)
      fd = create_file(dir, path, &h, size, 1);
  }
  if (fd < 0)
    goto refused;
  c = calloc(1, sizeof(*c));
  if (!c) {
    close(fd);
    goto refused;
  }
  c->fd = fd;
  c->family = family;
  c->n_tables = n_tables;
  c->stride = rec_stride(family);
  memcpy(c->digest, dg, 32);
  memcpy(&c->seed, dg, sizeof(c->seed));
  c->budget = bg;
  c->cap = cap;
  /* Marks the file used now (the budget's order), then counts the folder. */
  (void)futimens(fd, NULL);
  if (flock(bfd, LOCK_EX) == 0) {
    budget_sweep(dir, bg, cap, name);
    flock(bfd, LOCK_UN);
  }
  close(bfd);
  atomic_fetch_add_explicit(&s_files, 1, memory_order_relaxed);
  return c;
refused:
  if (bg)
    munmap(bg, KC_PAGE);
  if (bfd >= 0)
    close(bfd);
  atomic_fetch_add_explicit(&s_refused, 1, memory_order_relaxed);
  return NULL;
}

void ys__kcache_close(ys__kcache *c)
{
  if (!c)
    return;
  close(c->fd);
  munmap(c->budget, KC_PAGE);
  free(c);
}

/* ---- records ---- */

typedef struct kc_rec_head {
  uint32_t built; /* KC_BUILT once the rest is written */
  int32_t cnt;
  uint64_t sum;
} kc_rec_head;

static off_t rec_offset(const ys__kcache *c, size_t table, int32_t chunk)
{
  return (off_t)KC_HEADER + ((off_t)table * KC_CHUNKS + chunk) * (off_t)c->stride;
}

static void pack(unsigned char *p, int family, int32_t cnt, const double *phi, const double *dphi,
                 const double *dphis, const double *dsu, const uint8_t *ok)
{
  const size_t d = (size_t)cnt * sizeof(double);
  memcpy(p, phi, d);
  memcpy(p + d, dphi, d);
  p += 2 * d;
  if (family) {
    memcpy(p, dphis, d);
    memcpy(p + d, dsu, d);
    p += 2 * d;
  }
  memcpy(p, ok, (size_t)cnt);
}

int ys__kcache_get(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt, double *phi,
                   double *dphi, double *dphis, double *dsu, uint8_t *ok)
{
  if (!c || table >= c->n_tables || chunk < 0 || chunk >= KC_CHUNKS || cnt <= 0 || cnt > YS__KCHUNK)
    return 0;
  unsigned char buf[16 + 4 * YS__KCHUNK * sizeof(double) + YS__KCHUNK];
  const size_t pb = payload_bytes(c->family, cnt), nb = 16 + pb;
  if (pread(c->fd, buf, nb, rec_offset(c, table, chunk)) != (ssize_t)nb)
    return 0;
  kc_rec_head rh;
  memcpy(&rh, buf, sizeof(rh));
  if (rh.built != KC_BUILT)
    return 0;
  const unsigned char *p = buf + 16;
  if (rh.cnt != cnt || rh.sum != rec_sum(c->seed, table, chunk, cnt, p, pb)) {
    atomic_fetch_add_explicit(&s_rejected, 1, memory_order_relaxed);
    return -1;
  }
  const size_t d = (size_t)cnt * sizeof(double);
  memcpy(phi + c0, p, d);
  memcpy(dphi + c0, p + d, d);
  p += 2 * d;
  if (c->family) {
    memcpy(dphis + c0, p, d);
    memcpy(dsu + c0, p + d, d);
    p += 2 * d;
  }
  /* ok is 0/1 for every node: anything else is not ours */
  for (int32_t i = 0; i < cnt; i++)
    if (p[i] > 1) {
      atomic_fetch_add_explicit(&s_rejected, 1, memory_order_relaxed);
      return -1;
    }
  memcpy(ok + c0, p, (size_t)cnt);
  atomic_fetch_add_explicit(&s_read, 1, memory_order_relaxed);
  return 1;
}

static int rec_lock(ys__kcache *c, size_t table, int32_t chunk, int type, int cmd)
{
  struct flock fl;
  memset(&fl, 0, sizeof(fl));
  fl.l_type = (short)type;
  fl.l_whence = SEEK_SET;
  fl.l_start = rec_offset(c, table, chunk);
  fl.l_len = (off_t)c->stride;
  return fcntl(c->fd, cmd, &fl);
}

int ys__kcache_claim(ys__kcache *c, size_t table, int32_t chunk, int wait)
{
  if (!c || table >= c->n_tables || chunk < 0 || chunk >= KC_CHUNKS)
    return -1;
  /* polled, not F_OFD_SETLKW: a builder that is stopped (not dead) must not
   * stop us; a chunk takes tens of microseconds to build */
  for (int i = 0; i < (wait ? 20000 : 1); i++) {
    if (rec_lock(c, table, chunk, F_WRLCK, F_OFD_SETLK) == 0)
      return 1;
    if (errno != EAGAIN && errno != EACCES && errno != EINTR)
      return -1; /* no locks here: build without one */
    if (!wait) {
      atomic_fetch_add_explicit(&s_deferred, 1, memory_order_relaxed);
      return 0;
    }
    const struct timespec ts = {0, 100000};
    nanosleep(&ts, NULL);
  }
  return -1;
}

void ys__kcache_release(ys__kcache *c, size_t table, int32_t chunk)
{
  if (c)
    (void)rec_lock(c, table, chunk, F_UNLCK, F_OFD_SETLK);
}

void ys__kcache_put(ys__kcache *c, size_t table, int32_t chunk, int32_t c0, int32_t cnt,
                    const double *phi, const double *dphi, const double *dphis, const double *dsu,
                    const uint8_t *ok)
{
  if (!c || table >= c->n_tables || chunk < 0 || chunk >= KC_CHUNKS || cnt <= 0 || cnt > YS__KCHUNK)
    return;
  /* Not read again first: ys__kcache_get found it missing a moment ago,
   * and a record another process wrote since is rewritten with the same
   * bytes. */
  const off_t at = rec_offset(c, table, chunk);
  const size_t pb = payload_bytes(c->family, cnt), nb = 16 + pb;
  /* the pages the record touches, counted whole: the budget never
   * undercounts what the file system allocates */
  const uint64_t pages = (uint64_t)((at + (off_t)nb - 1) / KC_PAGE - at / KC_PAGE + 1);
  const uint64_t bytes = pages * KC_PAGE;
  const uint64_t before = atomic_fetch_add(&c->budget->used, bytes);
  if (before + bytes > c->cap) {
    atomic_fetch_sub(&c->budget->used, bytes);
    atomic_fetch_add_explicit(&s_full, 1, memory_order_relaxed);
    return;
  }
  unsigned char buf[16 + 4 * YS__KCHUNK * sizeof(double) + YS__KCHUNK];
  pack(buf + 16, c->family, cnt, phi + c0, dphi + c0, c->family ? dphis + c0 : NULL,
       c->family ? dsu + c0 : NULL, ok + c0);
  kc_rec_head rh = {
      .built = 0, .cnt = cnt, .sum = rec_sum(c->seed, table, chunk, cnt, buf + 16, pb)};
  memcpy(buf, &rh, sizeof(rh));
  const uint32_t mark = KC_BUILT;
  if (pwrite(c->fd, buf, nb, at) != (ssize_t)nb ||
      pwrite(c->fd, &mark, sizeof(mark), at) != (ssize_t)sizeof(mark)) {
    /* ENOSPC or the like: the record stays "not built" */
    atomic_fetch_add_explicit(&s_full, 1, memory_order_relaxed);
    return;
  }
  atomic_fetch_add_explicit(&s_written, 1, memory_order_relaxed);
}
