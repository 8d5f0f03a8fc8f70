/* test_kcache.c: the host-shared root-table cache (yawsweep/rotor.h,
 * ys_table_cache_use; libcore/src/aero/kcache.c). A table is the same bits
 * with the cache off, cold (written), warm (read) and after every kind of
 * damage to the cache's folder: records corrupted, records a writer left
 * half written, foreign and stale files, a symbolic link in a file's place,
 * concurrent processes building the same slots (one of them killed), a
 * budget too small for the job, and a folder that must be refused. */
#define _GNU_SOURCE /* nftw's FTW_DEPTH | FTW_PHYS, SEEK_DATA */
#include <dirent.h>
#include <fcntl.h>
#include <ftw.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "yawsweep/job.h"
#include "yawsweep/rotor.h"
#include "yawsweep/sweep.h"
#include "ys_test.h"

static char g_dir[64];
static char g_cache[128];
static char g_old_cwd[4096];

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
  (void)st;
  (void)flag;
  (void)ftw;
  return remove(path);
}

static int setup_dir(void **state)
{
  (void)state;
  snprintf(g_dir, sizeof(g_dir), "/tmp/ys_kcache_XXXXXX");
  if (mkdtemp(g_dir) == NULL || getcwd(g_old_cwd, sizeof(g_old_cwd)) == NULL || chdir(g_dir) != 0)
    return -1;
  snprintf(g_cache, sizeof(g_cache), "%s/cache", g_dir);
  return 0;
}

static int teardown_dir(void **state)
{
  (void)state;
  ys_table_cache_use(NULL, 0, NULL, 0);
  if (chdir(g_old_cwd) != 0)
    return -1;
  return nftw(g_dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* Regions 2 and 3 (pitch nodes: several slots), two profiles, three yaws. */
static ys_job job_of(const char *momentum)
{
  char text[1024];
  snprintf(text, sizeof(text),
           "name: kc\nturbine: builtin\nmodel:\n  momentum: %s\n"
           "  resolution: {radial: 10, azimuth: 8}\n"
           "grid:\n  shear: [0.0, 0.2]\n  veer_deg: [8]\n  wind_speed: [7, 15]\n"
           "  yaw_deg: [-20, 0, 25]\n  gain: [1.0]\n",
           momentum);
  FILE *f = fopen("kc.yaml", "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
  ys_job job;
  ys_diag d;
  if (ys_job_load_yaml("kc.yaml", &job, &d) != YS_OK) {
    char buf[1400];
    fail_msg("kc.yaml: %s", ys_diag_format(&d, buf, sizeof(buf)));
  }
  return job;
}

static size_t n_cells(const ys_job *job)
{
  return ys_job_pairs(job) * job->yaw.n * job->gain.n;
}

/* The whole job on a rotor of its own (so that nothing is kept from an
 * earlier call), into cells (n_cells), and what the cache did meanwhile. */
static void sweep(const ys_job *job, ys_cell *cells, ys_table_cache_stats *delta)
{
  ys_table_cache_stats a, b;
  ys_table_cache_get_stats(&a);
  ys_rotor *rotor;
  assert_int_equal(
      ys_rotor_create(&job->turbine, job->model.n_radial, job->model.n_azimuth, &rotor), YS_OK);
  const size_t per = job->yaw.n * job->gain.n;
  for (size_t p = 0; p < ys_job_pairs(job); p++) {
    ys_cell ref;
    assert_int_equal(ys_sweep_pair(rotor, job, p, cells + p * per, &ref), YS_OK);
  }
  ys_rotor_destroy(rotor);
  ys_table_cache_get_stats(&b);
  delta->built = b.built - a.built;
  delta->read = b.read - a.read;
  delta->written = b.written - a.written;
  delta->rejected = b.rejected - a.rejected;
  delta->full = b.full - a.full;
  delta->files = b.files - a.files;
  delta->replaced = b.replaced - a.replaced;
  delta->evicted = b.evicted - a.evicted;
  delta->refused = b.refused - a.refused;
  delta->deferred = b.deferred - a.deferred;
  delta->privatized = b.privatized - a.privatized;
}

static void show(const char *what, const ys_table_cache_stats *s)
{
  printf("    %-28s built %llu, read %llu, written %llu, rejected %llu, full %llu, files %llu, "
         "replaced %llu, evicted %llu, refused %llu, deferred %llu\n",
         what, (unsigned long long)s->built, (unsigned long long)s->read,
         (unsigned long long)s->written, (unsigned long long)s->rejected,
         (unsigned long long)s->full, (unsigned long long)s->files, (unsigned long long)s->replaced,
         (unsigned long long)s->evicted, (unsigned long long)s->refused,
         (unsigned long long)s->deferred);
}

static void use_cache(uint64_t cap)
{
  char why[512];
  if (ys_table_cache_use(g_cache, cap, why, sizeof(why)) != YS_OK)
    fail_msg("ys_table_cache_use: %s", why);
}

/* The cache's slot files, by name, into names (at most max). */
static size_t cache_files(char names[][64], size_t max)
{
  DIR *d = opendir(g_cache);
  assert_non_null(d);
  size_t n = 0;
  for (struct dirent *e; (e = readdir(d)) != NULL;)
    if (strlen(e->d_name) == 35 && strcmp(e->d_name + 32, ".kt") == 0 && n < max)
      memcpy(names[n++], e->d_name, 36); /* 32 hex digits, ".kt" and the NUL */
  closedir(d);
  return n;
}

/* Bytes the folder's files take (allocated blocks). */
static uint64_t cache_usage(void)
{
  DIR *d = opendir(g_cache);
  assert_non_null(d);
  uint64_t used = 0;
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    struct stat sb;
    if (fstatat(dirfd(d), e->d_name, &sb, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(sb.st_mode))
      used += (uint64_t)sb.st_blocks * 512u;
  }
  closedir(d);
  return used;
}

/* Calls fn(fd, offset, length) on every data extent of every slot file. */
static void each_extent(void (*fn)(int fd, off_t at, off_t len, void *arg), void *arg)
{
  char names[512][64];
  const size_t n = cache_files(names, 512);
  assert_true(n > 0);
  for (size_t i = 0; i < n; i++) {
    char path[256];
    snprintf(path, sizeof(path), "%s/%s", g_cache, names[i]);
    const int fd = open(path, O_RDWR);
    assert_true(fd >= 0);
    const off_t end = lseek(fd, 0, SEEK_END);
    for (off_t at = 4096; at < end;) {
      const off_t d = lseek(fd, at, SEEK_DATA);
      if (d < 0)
        break;
      off_t h = lseek(fd, d, SEEK_HOLE);
      h = h < 0 ? end : h;
      fn(fd, d, h - d, arg);
      at = h;
    }
    close(fd);
  }
}

/* ---- the cases ---- */

/* A case's job, its cells without the cache (ref, and got for the case's
 * own), and what that reference sweep did (*off). */
typedef struct kc_case {
  ys_job job;
  size_t n;
  ys_cell *ref, *got;
} kc_case;

static void reference(kc_case *k, const char *momentum, ys_table_cache_stats *off)
{
  k->job = job_of(momentum);
  k->n = n_cells(&k->job);
  k->ref = calloc(k->n, sizeof(ys_cell));
  k->got = calloc(k->n, sizeof(ys_cell));
  assert_non_null(k->ref);
  assert_non_null(k->got);
  ys_table_cache_use(NULL, 0, NULL, 0);
  sweep(&k->job, k->ref, off);
}

static void case_free(kc_case *k)
{
  free(k->ref);
  free(k->got);
  ys_job_free(&k->job);
}

static void check_modes(const char *momentum)
{
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, momentum, &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  show("off", &s);
  assert_true(s.built > 0);
  assert_int_equal(s.files + s.read + s.written, 0);

  use_cache(0);
  sweep(job, got, &s);
  show("cold", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_true(s.files > 0);
  assert_int_equal(s.read, 0);
  assert_int_equal(s.written, s.built); /* every chunk built was written */
  const uint64_t built_cold = s.built;

  memset(got, 0x5a, n * sizeof(ys_cell));
  sweep(job, got, &s);
  show("warm", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(s.built, 0); /* everything read */
  assert_int_equal(s.read, built_cold);
  assert_int_equal(s.rejected + s.replaced, 0);
  case_free(&k);
}

static void modes_unified(void **state)
{
  (void)state;
  check_modes("unified"); /* skew families */
}

static void modes_normal(void **state)
{
  (void)state;
  check_modes("normal"); /* one table per station */
}

/* Flips one byte in every 9973 of the records' bytes: about one record in
 * five (the others read as they were). */
static void flip(int fd, off_t at, off_t len, void *arg)
{
  size_t *count = arg;
  for (off_t o = at + 40; o < at + len; o += 9973) {
    unsigned char c;
    assert_int_equal(pread(fd, &c, 1, o), 1);
    c ^= 0x10;
    assert_int_equal(pwrite(fd, &c, 1, o), 1);
    (*count)++;
  }
}

/* Zeroes every mark of the file (the header's marks_bytes, after the
 * header page): "not written" with the nodes there, as a writer killed
 * before its last store leaves a chunk. */
static void unmark_file(int fd, off_t at, off_t len, void *arg)
{
  (void)at;
  (void)len;
  (void)arg;
  uint64_t marks = 0;
  assert_int_equal(pread(fd, &marks, 8, 56), 8); /* kc_header.marks_bytes */
  assert_true(marks > 0 && marks < ((uint64_t)1 << 32));
  char *zero = calloc(1, (size_t)marks);
  assert_non_null(zero);
  assert_int_equal(pwrite(fd, zero, (size_t)marks, 4096), (ssize_t)marks);
  free(zero);
}

/* Calls fn once per slot file. */
static void each_file(void (*fn)(int fd, off_t at, off_t len, void *arg), void *arg)
{
  char names[512][64];
  const size_t n = cache_files(names, 512);
  assert_true(n > 0);
  for (size_t i = 0; i < n; i++) {
    char path[256];
    snprintf(path, sizeof(path), "%s/%s", g_cache, names[i]);
    const int fd = open(path, O_RDWR);
    assert_true(fd >= 0);
    fn(fd, 0, 0, arg);
    close(fd);
  }
}

static void damaged_records(void **state)
{
  (void)state;
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "unified", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  use_cache(0);
  sweep(job, got, &s);
  const uint64_t built = s.built;
  assert_memory_equal(got, ref, n * sizeof(ys_cell));

  size_t flipped = 0;
  each_extent(flip, &flipped);
  printf("    %zu bytes flipped\n", flipped);
  memset(got, 0x5a, n * sizeof(ys_cell));
  sweep(job, got, &s);
  show("corrupted", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_true(s.rejected > 0);
  assert_true(s.read > 0);
  /* each one rejected (or whose mark was hit) is built again, and written
   * over the damaged record */
  assert_true(s.built >= s.rejected);
  assert_int_equal(s.read + s.built, built);
  assert_int_equal(s.written, s.built);

  /* A writer that died before marking its records: read as missing. */
  each_file(unmark_file, NULL);
  memset(got, 0x5a, n * sizeof(ys_cell));
  sweep(job, got, &s);
  show("unmarked", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(s.read, 0);
  assert_int_equal(s.rejected, 0);
  assert_int_equal(s.built, built);
  assert_int_equal(s.written, built);
  /* and written again: the next run reads everything */
  sweep(job, got, &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(s.read, built);
  case_free(&k);
}

static void foreign_files(void **state)
{
  (void)state;
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "normal", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  use_cache(0);
  sweep(job, got, &s);
  const uint64_t files = s.files, built = s.built;
  char names[512][64];
  const size_t nf = cache_files(names, 512);
  assert_int_equal(nf, files);
  assert_true(nf >= 3);
  /* File 0: another header (a file of another version or key); file 1:
   * cut short; file 2: a symbolic link to a file of ours elsewhere. */
  char path[256], target[256];
  snprintf(path, sizeof(path), "%s/%s", g_cache, names[0]);
  int fd = open(path, O_RDWR);
  assert_true(fd >= 0);
  assert_int_equal(pwrite(fd, "YSKTCACX", 8, 0), 8);
  close(fd);
  snprintf(path, sizeof(path), "%s/%s", g_cache, names[1]);
  assert_int_equal(truncate(path, 8192), 0);
  snprintf(path, sizeof(path), "%s/%s", g_cache, names[2]);
  snprintf(target, sizeof(target), "%s/target", g_dir);
  assert_int_equal(rename(path, target), 0);
  assert_int_equal(symlink(target, path), 0);
  struct stat before;
  assert_int_equal(stat(target, &before), 0);

  memset(got, 0x5a, n * sizeof(ys_cell));
  sweep(job, got, &s);
  show("foreign", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(s.replaced, 3);
  assert_int_equal(s.files, files);
  assert_true(s.built > 0 && s.built < built); /* the three files' chunks */
  assert_int_equal(s.read + s.built, built);
  struct stat after, link_st;
  assert_int_equal(stat(target, &after), 0);
  assert_int_equal(after.st_mtim.tv_sec, before.st_mtim.tv_sec);
  assert_int_equal(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  assert_int_equal(lstat(path, &link_st), 0);
  assert_true(S_ISREG(link_st.st_mode)); /* the link replaced, not followed */
  case_free(&k);
}

/* Processes building the same slots at once, one killed part way: every
 * table the in-process one. */
static void concurrent_builders(void **state)
{
  (void)state;
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "unified", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  const uint64_t built = s.built;
  use_cache(0);
  pid_t pid[3];
  for (int k = 0; k < 3; k++) {
    pid[k] = fork();
    assert_true(pid[k] >= 0);
    if (pid[k] == 0) {
      ys_table_cache_stats cs;
      sweep(job, got, &cs);
      char name[32];
      snprintf(name, sizeof(name), "cells%d", k);
      FILE *f = fopen(name, "wb");
      const int ok = f && fwrite(got, sizeof(ys_cell), n, f) == n &&
                     fwrite(&cs, sizeof(cs), 1, f) == 1 && fclose(f) == 0;
      _exit(ok ? 0 : 3);
    }
  }
  usleep(150 * 1000);
  kill(pid[2], SIGKILL);
  uint64_t built_by_two = 0;
  for (int k = 0; k < 3; k++) {
    int st = 0;
    assert_int_equal(waitpid(pid[k], &st, 0), pid[k]);
    if (k < 2) {
      assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
      char name[32];
      snprintf(name, sizeof(name), "cells%d", k);
      FILE *f = fopen(name, "rb");
      assert_non_null(f);
      memset(got, 0x5a, n * sizeof(ys_cell));
      ys_table_cache_stats cs;
      assert_int_equal(fread(got, sizeof(ys_cell), n, f), n);
      assert_int_equal(fread(&cs, sizeof(cs), 1, f), 1);
      fclose(f);
      assert_memory_equal(got, ref, n * sizeof(ys_cell));
      printf("    builder %d: built %llu, read %llu, deferred %llu\n", k,
             (unsigned long long)cs.built, (unsigned long long)cs.read,
             (unsigned long long)cs.deferred);
      built_by_two += cs.built;
    } else {
      printf("    builder 2: %s\n", WIFSIGNALED(st) ? "killed part way" : "done before the kill");
    }
  }
  /* each chunk built once on the host (a claim given up under load aside):
   * the two that finished built at most what one alone builds, plus 5 % */
  assert_true(built_by_two <= built + built / 20);
  memset(got, 0x5a, n * sizeof(ys_cell));
  sweep(job, got, &s);
  show("after the builders", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(s.read, built);
  assert_int_equal(s.rejected, 0);
  case_free(&k);
}

static void check_budget(void)
{
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "normal", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  const uint64_t built = s.built;
  const uint64_t cap = 64 * 1024;
  use_cache(cap);
  sweep(job, got, &s);
  show("64 KiB budget", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  /* what does not fit is built in private pages (or without the cache, a
   * slot whose file does not fit), never written */
  assert_true(s.full > 0);
  assert_true(s.privatized > 0);
  assert_true(s.written > 0);
  assert_true(s.written < built);
  assert_int_equal(s.built, built);
  const uint64_t used = cache_usage();
  printf("    the folder takes %llu bytes of a %llu-byte budget\n", (unsigned long long)used,
         (unsigned long long)cap);
  /* the pages counted, plus what a disk file system spends on a sparse
   * file's extents (none on tmpfs) */
  assert_true(used <= cap + cap / 8);
  /* A larger budget: the job's files fit; a smaller one then evicts the
   * least recently used files when the next slot is opened. */
  use_cache(64ull << 20);
  sweep(job, got, &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  const uint64_t big = cache_usage();
  use_cache(big / 2);
  sweep(job, got, &s);
  show("half the budget", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_true(s.evicted > 0);
  assert_true(cache_usage() <= big / 2);
  case_free(&k);
}

static void budget(void **state)
{
  (void)state;
  check_budget(); /* in /tmp: a disk file system here */
}

/* The same in /dev/shm (tmpfs, the default place), whose pages the budget
 * counts exactly. */
static void budget_tmpfs(void **state)
{
  (void)state;
  char dir[64] = "/dev/shm/ys_kcache_XXXXXX";
  if (mkdtemp(dir) == NULL) {
    printf("    skipped: no /dev/shm to make a folder in\n");
    return;
  }
  snprintf(g_cache, sizeof(g_cache), "%s/cache", dir);
  check_budget();
  ys_table_cache_use(NULL, 0, NULL, 0);
  assert_int_equal(nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS), 0);
  snprintf(g_cache, sizeof(g_cache), "%s/cache", g_dir);
}

/* A skewed closure's slots on a budget that cannot hold them: the slot
 * becomes the process's own part way (its private copy), the same cells. */
static void budget_family(void **state)
{
  (void)state;
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "unified", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  const uint64_t built = s.built;
  use_cache(3u << 20); /* two files' marks and a few of their pages */
  sweep(job, got, &s);
  show("3 MiB budget, families", &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_true(s.full > 0);
  assert_true(s.privatized > 0); /* a slot went private part way */
  assert_true(s.written > 0 && s.written < built);
  assert_int_equal(s.built, built);
  assert_true(cache_usage() <= (3u << 20) + (3u << 17));
  case_free(&k);
}

static int write_file(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  if (!f)
    return 0;
  const int ok = fputs(text, f) >= 0;
  return fclose(f) == 0 && ok;
}

/* A file system that fills up (a 4 MiB tmpfs in a mount namespace of the
 * test's own): no SIGBUS, the same cells, a slot that stops fitting
 * becomes the process's own part way, the slots that do not fit at all
 * are built in the process. */
static void full_file_system(void **state)
{
  (void)state;
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "unified", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  char mnt[256];
  snprintf(mnt, sizeof(mnt), "%s/small", g_dir);
  assert_int_equal(mkdir(mnt, 0700), 0);
  const pid_t pid = fork();
  assert_true(pid >= 0);
  if (pid == 0) {
    /* root: a mount namespace; else a user namespace too, where an
     * ordinary user may mount a tmpfs */
    const uid_t uid = geteuid();
    const gid_t gid = getegid();
    if (unshare(uid == 0 ? CLONE_NEWNS : CLONE_NEWUSER | CLONE_NEWNS) != 0)
      _exit(77);
    if (uid != 0) { /* this user is root of the namespace */
      char map[64];
      snprintf(map, sizeof(map), "0 %lu 1", (unsigned long)uid);
      if (!write_file("/proc/self/setgroups", "deny") || !write_file("/proc/self/uid_map", map))
        _exit(77);
      snprintf(map, sizeof(map), "0 %lu 1", (unsigned long)gid);
      if (!write_file("/proc/self/gid_map", map))
        _exit(77);
    }
    if (mount(NULL, "/", NULL, MS_REC | MS_PRIVATE, NULL) != 0 ||
        mount("ys-kcache", mnt, "tmpfs", 0, "size=4m,mode=0700") != 0)
      _exit(77);
    char dir[300], why[512];
    snprintf(dir, sizeof(dir), "%s/cache", mnt);
    if (ys_table_cache_use(dir, (uint64_t)1 << 40, why, sizeof(why)) != YS_OK)
      _exit(4);
    ys_table_cache_stats cs;
    sweep(job, got, &cs);
    printf("    in 4 MiB: built %llu, written %llu, full %llu, slots private %llu, refused %llu\n",
           (unsigned long long)cs.built, (unsigned long long)cs.written,
           (unsigned long long)cs.full, (unsigned long long)cs.privatized,
           (unsigned long long)cs.refused);
    fflush(stdout);
    if (memcmp(got, ref, n * sizeof(ys_cell)) != 0)
      _exit(5);
    _exit(cs.privatized > 0 && cs.written > 0 ? 0 : 6);
  }
  int st = 0;
  assert_int_equal(waitpid(pid, &st, 0), pid);
  if (WIFEXITED(st) && WEXITSTATUS(st) == 77) {
    printf("    skipped: no mount namespace or tmpfs here\n");
  } else {
    if (WIFSIGNALED(st))
      fail_msg("the process on a full tmpfs died of signal %d", WTERMSIG(st));
    assert_true(WIFEXITED(st));
    if (WEXITSTATUS(st) != 0)
      fail_msg("the process on a full tmpfs exited %d (5: other cells, 6: the file system "
               "never filled)",
               WEXITSTATUS(st));
  }
  case_free(&k);
}

/* A file in use (a rotor of this process holds its slot) is never evicted;
 * once its rotor is gone it can be. */
static void in_use_not_evicted(void **state)
{
  (void)state;
  ys_job a = job_of("normal"), b = job_of("heck");
  use_cache(0);
  ys_rotor *ra;
  assert_int_equal(ys_rotor_create(&a.turbine, a.model.n_radial, a.model.n_azimuth, &ra), YS_OK);
  const size_t per = a.yaw.n * a.gain.n;
  ys_cell *cells = calloc(n_cells(&a) + n_cells(&b), sizeof(ys_cell));
  assert_non_null(cells);
  for (size_t p = 0; p < ys_job_pairs(&a); p++) {
    ys_cell ref;
    assert_int_equal(ys_sweep_pair(ra, &a, p, cells + p * per, &ref), YS_OK);
  }
  char names[512][64];
  const size_t na = cache_files(names, 512);
  assert_true(na > 0);
  /* a budget below what a's files take: b's slots evict all they can */
  use_cache(cache_usage() / 4);
  ys_table_cache_stats s;
  sweep(&b, cells, &s);
  show("b, a's rotor alive", &s);
  for (size_t i = 0; i < na; i++) {
    char path[256];
    snprintf(path, sizeof(path), "%s/%s", g_cache, names[i]);
    if (access(path, F_OK) != 0)
      fail_msg("%s was evicted while a rotor used it", names[i]);
  }
  ys_rotor_destroy(ra);
  sweep(&b, cells, &s);
  show("b, a's rotor gone", &s);
  size_t left = 0;
  for (size_t i = 0; i < na; i++) {
    char path[256];
    snprintf(path, sizeof(path), "%s/%s", g_cache, names[i]);
    left += access(path, F_OK) == 0;
  }
  printf("    %zu of a's %zu files left\n", left, na);
  assert_true(left < na);
  free(cells);
  ys_job_free(&a);
  ys_job_free(&b);
}

static void refused_folders(void **state)
{
  (void)state;
  char why[512], path[256];
  snprintf(path, sizeof(path), "%s/open", g_dir);
  assert_int_equal(mkdir(path, 0777), 0);
  assert_int_equal(chmod(path, 0777), 0);
  assert_int_equal(ys_table_cache_use(path, 0, why, sizeof(why)), YS_ERR_IO);
  printf("    %s\n", why);
  assert_non_null(strstr(why, "writable by other users"));
  assert_non_null(strstr(why, path));
  snprintf(path, sizeof(path), "%s/file", g_dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fclose(f);
  assert_int_equal(ys_table_cache_use(path, 0, why, sizeof(why)), YS_ERR_IO);
  printf("    %s\n", why);
  assert_non_null(strstr(why, "not a directory"));
  snprintf(path, sizeof(path), "%s/file/below", g_dir);
  assert_int_equal(ys_table_cache_use(path, 0, why, sizeof(why)), YS_ERR_IO);
  printf("    %s\n", why);
  assert_non_null(strstr(why, path));
  /* missing parents are made */
  snprintf(path, sizeof(path), "%s/new/parents", g_dir);
  assert_int_equal(ys_table_cache_use(path, 0, why, sizeof(why)), YS_OK);
  struct stat sb;
  assert_int_equal(stat(path, &sb), 0);
  assert_int_equal(sb.st_mode & 0777, 0700);
  ys_table_cache_use(NULL, 0, NULL, 0);
  assert_int_equal(ys_table_cache_use("", 0, why, sizeof(why)), YS_ERR_INVAL);
  /* the cache stays off after a refusal */
  char dir[256];
  assert_int_equal(ys_table_cache_budget(dir, sizeof(dir)), 0);
  assert_string_equal(dir, "");
  /* the default folder */
  setenv("YAWSWEEP_TABLE_CACHE", "/somewhere/else", 1);
  assert_string_equal(ys_table_cache_default_dir(dir, sizeof(dir)), "/somewhere/else");
  setenv("YAWSWEEP_TABLE_CACHE", "off", 1);
  assert_null(ys_table_cache_default_dir(dir, sizeof(dir)));
  unsetenv("YAWSWEEP_TABLE_CACHE");
  char want[64];
  snprintf(want, sizeof(want), "/dev/shm/yawsweep-%lu", (unsigned long)geteuid());
  assert_string_equal(ys_table_cache_default_dir(dir, sizeof(dir)), want);
}

/* Written by one kernel, read by another: the same bits. */
static void across_kernels(void **state)
{
  (void)state;
  const char *wide = ys_kernel_available("avx512") ? "avx512"
                     : ys_kernel_available("avx2") ? "avx2"
                                                   : NULL;
  if (wide == NULL) {
    printf("    skipped: this CPU runs the generic kernel only\n");
    return;
  }
  const char *was = ys_kernel_name();
  assert_int_equal(ys_kernel_use(wide), YS_OK);
  kc_case k;
  ys_table_cache_stats s;
  reference(&k, "unified", &s);
  ys_job *job = &k.job;
  const size_t n = k.n;
  ys_cell *ref = k.ref, *got = k.got;
  use_cache(0);
  assert_int_equal(ys_kernel_use("generic"), YS_OK);
  sweep(job, got, &s);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(ys_kernel_use(wide), YS_OK);
  memset(got, 0x5a, n * sizeof(ys_cell));
  sweep(job, got, &s);
  show("generic's, read by wide", &s);
  assert_true(s.read > 0);
  assert_int_equal(s.built, 0);
  assert_memory_equal(got, ref, n * sizeof(ys_cell));
  assert_int_equal(ys_kernel_use(was), YS_OK);
  case_free(&k);
}

/* The job of service.table_cache (regions 1.5 to 3, four wind speeds)
 * cut into runs of 2 and 1 yaws, on two "workers" (a rotor and a memo
 * each) in one order, then on two new ones in another order with another
 * split between them, a pair's reference solved by whichever run of it
 * comes first and given to the other: what the second pair builds from
 * the cache the first left is nothing. (A case's bounds that grew as the
 * hull of everything the case, or a thread's canonical case, evaluated
 * built chunks between what one history read and another's: 4,058 here.) */
static void warm_any_split(void **state)
{
  (void)state;
  FILE *f = fopen("tc.yaml", "w");
  assert_non_null(f);
  fputs("name: tc\nturbine: builtin\nmodel:\n  resolution: {radial: 12, azimuth: 8}\n"
        "grid:\n  shear: [0.0, 0.15, 0.3]\n  veer_deg: [0, 10]\n  wind_speed: [5, 9, 13, 17]\n"
        "  yaw_deg: [-25, 0, 20]\n  gain: [0.9, 1.1]\n",
        f);
  assert_int_equal(fclose(f), 0);
  ys_job job;
  ys_diag d;
  assert_int_equal(ys_job_load_yaml("tc.yaml", &job, &d), YS_OK);
  use_cache(0);
  const size_t np = ys_job_pairs(&job), ng = job.gain.n, per = job.yaw.n * ng;
  ys_cell *cells[2], *refs = calloc(np, sizeof(ys_cell));
  int *have = calloc(np, sizeof(int));
  cells[0] = calloc(np * per, sizeof(ys_cell));
  cells[1] = calloc(np * per, sizeof(ys_cell));
  assert_true(refs && have && cells[0] && cells[1]);
  uint64_t built[2];
  for (int pass = 0; pass < 2; pass++) {
    ys_rotor *r[2];
    ys_sweep_memo *mo[2];
    for (int w = 0; w < 2; w++) {
      assert_int_equal(
          ys_rotor_create(&job.turbine, job.model.n_radial, job.model.n_azimuth, &r[w]), YS_OK);
      assert_int_equal(ys_sweep_memo_create(&mo[w]), YS_OK);
    }
    memset(have, 0, np * sizeof(int));
    ys_table_cache_stats a, b;
    ys_table_cache_get_stats(&a);
    /* item k: pair k / 2, yaws [0, 2) or [2, 3); forwards alternating
     * between the workers, then backwards in threes */
    for (size_t i = 0; i < 2 * np; i++) {
      const size_t k = pass == 0 ? i : 2 * np - 1 - i, p = k / 2, q = k % 2;
      const int w = pass == 0 ? (int)(k % 2) : (int)((k / 3) % 2);
      const size_t y0 = q ? 2 : 0, y1 = q ? 3 : 2;
      ys_cell ref;
      assert_int_equal(ys_sweep_yaws_memo(r[w], &job, p, y0, y1, have[p] ? &refs[p] : NULL, mo[w],
                                          cells[pass] + p * per + y0 * ng, &ref),
                       YS_OK);
      if (!have[p]) {
        refs[p] = ref;
        have[p] = 1;
      }
    }
    ys_table_cache_get_stats(&b);
    built[pass] = b.built - a.built;
    for (int w = 0; w < 2; w++) {
      ys_rotor_destroy(r[w]);
      ys_sweep_memo_destroy(mo[w]);
    }
  }
  printf("    one split built %llu chunks; the other, on the folder it left, %llu\n",
         (unsigned long long)built[0], (unsigned long long)built[1]);
  assert_true(built[0] > 0);
  assert_int_equal(built[1], 0);
  assert_memory_equal(cells[0], cells[1], np * per * sizeof(ys_cell));
  free(cells[0]);
  free(cells[1]);
  free(refs);
  free(have);
  ys_job_free(&job);
}

int main(int argc, char **argv)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup_dir, teardown_dir)
  const struct CMUnitTest tests[] = {
      T(modes_unified),      T(modes_normal),        T(damaged_records),
      T(foreign_files),      T(concurrent_builders), T(budget),
      T(budget_tmpfs),       T(budget_family),       T(full_file_system),
      T(in_use_not_evicted), T(refused_folders),     T(across_kernels),
      T(warm_any_split),
  };
#undef T
  return ys_test_main(tests, sizeof(tests) / sizeof(tests[0]), argc, argv);
}
