/* dds_seeds.c: ys_dds_seeds DIR writes the seed corpora of the DDS sample
 * fuzz targets (DIR/fuzz_dds_TYPE/NAME.cdr): well-formed samples that reach
 * the deep end of each take path of the fuzz coordinator (fuzz_dds.c): a
 * result that is accepted, a refusal, a status that joins, the Progress of
 * a rival and of a lead that finished, the lead's ServiceStatus, its Job,
 * its assignments and the job's table header. Run by hand when the types or the fuzz coordinator
 * change; the files are in the repository. Each seed is decoded again and
 * must come back (a round trip through yf_dds_decode). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_dds.h"

static const char *dir;
#define YS__SEED_MAX_NODES 256

static void put(const char *target, const char *name, const dds_topic_descriptor_t *desc,
                const void *sample)
{
  static uint8_t buf[1 << 20];
  size_t n = yf_dds_encode(desc, sample, buf, sizeof(buf));
  if (n == 0) {
    fprintf(stderr, "ys_dds_seeds: %s/%s does not fit\n", target, name);
    exit(1);
  }
  void *back = calloc(1, desc->m_size);
  if (back == NULL || !yf_dds_decode(desc, buf, n, back)) {
    fprintf(stderr, "ys_dds_seeds: %s/%s does not decode\n", target, name);
    exit(1);
  }
  yf_dds_free(desc, back);
  free(back);
  char path[4096];
  snprintf(path, sizeof(path), "%s/%s", dir, target);
  if (mkdir(path, 0755) != 0 && errno != EEXIST) {
    perror(path);
    exit(1);
  }
  snprintf(path, sizeof(path), "%s/%s/%s.cdr", dir, target, name);
  FILE *f = fopen(path, "wb");
  if (f == NULL || fwrite(buf, 1, n, f) != n || fclose(f) != 0) {
    perror(path);
    exit(1);
  }
}

static yawsweep_Cell cell(double ratio)
{
  yawsweep_Cell x;
  memset(&x, 0, sizeof(x));
  x.power_ratio = x.rotor_speed_ratio = x.torque_ratio = x.thrust_ratio = ratio;
  x.omega = 1.2;
  x.power = 2.0e6;
  x.torque = 1.5e6;
  x.thrust = 4.0e5;
  return x;
}

/* Result: item 0 from w0, as assigned; item 1 refused; item 2 with a
 * sequence number nobody issued. */
static void seeds_results(ys__cjob *j)
{
  for (uint32_t k = 0; k < 3; k++) {
    const ys__range rg = ys__cut_item(&j->cut, k);
    const uint32_t np = rg.pair_end - rg.pair_begin;
    const uint64_t nc = ys__range_points(&j->cut, &rg);
    yawsweep_Result r;
    memset(&r, 0, sizeof(r));
    ys__strlcpy(r.job_id, YF_JOB_ID, sizeof(r.job_id));
    ys__strlcpy(r.worker_id, YF_WORKER0, sizeof(r.worker_id));
    r.item = k;
    r.job_hash = j->hash;
    r.seq = k == 2 ? YF_SEQ_BASE + 77 : YF_SEQ_BASE + 1 + k;
    r.pair_begin = rg.pair_begin;
    r.pair_end = rg.pair_end;
    r.yaw_begin = rg.yaw_begin;
    r.yaw_end = rg.yaw_end;
    r.compute_seconds = 0.01;
    yawsweep_Cell refs[8], cells[64];
    for (uint32_t p = 0; p < np && p < 8; p++)
      refs[p] = cell(1.0);
    for (uint64_t q = 0; q < nc && q < 64; q++)
      cells[q] = cell(0.9);
    if (k == 1) {
      r.status = YS_ERR_UNSUPPORTED;
    } else {
      r.reference._buffer = refs;
      r.reference._length = r.reference._maximum = np;
      r.cells._buffer = cells;
      r.cells._length = r.cells._maximum = (uint32_t)nc;
    }
    char name[32];
    snprintf(name, sizeof(name), k == 0 ? "accepted" : k == 1 ? "refusal" : "unknown-seq");
    put("fuzz_dds_result", name, &yawsweep_Result_desc, &r);
  }
}

/* WorkerStatus: w0's next beat, a new worker, one that claims too much. */
static void seeds_statuses(void)
{
  for (int k = 0; k < 3; k++) {
    yawsweep_WorkerStatus s;
    memset(&s, 0, sizeof(s));
    ys__strlcpy(s.worker_id, k == 1 ? "w2" : YF_WORKER0, sizeof(s.worker_id));
    ys__strlcpy(s.host, "fuzzhost", sizeof(s.host));
    ys__strlcpy(s.version, "0.1.0", sizeof(s.version));
    s.pid = k == 1 ? 200 : 100;
    s.protocol = yawsweep_PROTOCOL_VERSION;
    s.state = yawsweep_WORKER_READY;
    s.capacity = k == 2 ? 1000 : 2;
    s.load = 1;
    s.heartbeat = 2;
    s.heartbeat_period = 0.5;
    s.items_done = 3;
    s.points_done = 30;
    s.compute_seconds = 0.5;
    put("fuzz_dds_status",
        k == 0   ? "beat"
        : k == 1 ? "join"
                 : "capacity",
        &yawsweep_WorkerStatus_desc, &s);
  }
}

/* Progress: a rival with more points, the lead done, the lead failed. */
static void seeds_progress(ys__cjob *j)
{
  for (int k = 0; k < 3; k++) {
    yawsweep_Progress p;
    memset(&p, 0, sizeof(p));
    ys__strlcpy(p.job_id, YF_JOB_ID, sizeof(p.job_id));
    ys__strlcpy(p.coordinator_id, k == 0 ? "rival" : YF_LEAD, sizeof(p.coordinator_id));
    p.job_hash = j->hash;
    p.state = k == 0 ? yawsweep_JOB_RUNNING : k == 1 ? yawsweep_JOB_DONE : yawsweep_JOB_FAILED;
    p.points_total = j->points_total;
    p.points_done = k == 1 ? j->points_total : 10;
    p.items_total = j->n_items;
    p.items_done = k == 1 ? j->n_items : 4;
    p.eta_seconds = 1.0;
    put("fuzz_dds_progress",
        k == 0   ? "rival"
        : k == 1 ? "lead-done"
                 : "lead-failed",
        &yawsweep_Progress_desc, &p);
  }
}

/* ServiceStatus: the lead active with the job, the lead standing by, a
 * server with a table under the job's id. */
static void seeds_services(ys__cjob *j)
{
  for (int k = 0; k < 3; k++) {
    yawsweep_ServiceStatus s;
    memset(&s, 0, sizeof(s));
    char jobs[1][128];
    yawsweep_TableInfo t;
    memset(&t, 0, sizeof(t));
    ys__strlcpy(jobs[0], YF_JOB_ID, sizeof(jobs[0]));
    ys__strlcpy(s.service_id, k == 2 ? "server" : YF_LEAD, sizeof(s.service_id));
    s.role = k == 2 ? yawsweep_ROLE_SERVER : yawsweep_ROLE_COORDINATOR;
    s.state = k == 1 ? yawsweep_SERVICE_STANDBY : yawsweep_SERVICE_ACTIVE;
    ys__strlcpy(s.host, "fuzzhost", sizeof(s.host));
    s.pid = 300;
    s.protocol = yawsweep_PROTOCOL_VERSION;
    ys__strlcpy(s.version, "0.1.0", sizeof(s.version));
    s.heartbeat = 5;
    s.heartbeat_period = 0.5;
    s.jobs._buffer = jobs;
    s.jobs._length = s.jobs._maximum = 1;
    if (k == 2) {
      ys__strlcpy(t.job_id, YF_JOB_ID, sizeof(t.job_id));
      t.job_hash = j->hash;
      t.content_hash = 42;
      t.points = j->points_total;
      s.tables._buffer = &t;
      s.tables._length = s.tables._maximum = 1;
    }
    put("fuzz_dds_service",
        k == 0   ? "lead"
        : k == 1 ? "lead-standby"
                 : "server-table",
        &yawsweep_ServiceStatus_desc, &s);
  }
}

/* Job: the lead's sample of the fuzz job, as cut. */
static void seeds_job(ys__cjob *j)
{
  yawsweep_Job js;
  if (ys__job_to_sample(&j->job, YF_LEAD, &j->cut, &js) != YS_OK) {
    fprintf(stderr, "ys_dds_seeds: the job sample cannot be made\n");
    exit(1);
  }
  put("fuzz_dds_job", "lead", &yawsweep_Job_desc, &js);
  /* The same job as read from files: its turbine's sources travel too. */
  yawsweep_SourceFile src[2];
  memset(src, 0, sizeof(src));
  ys__strlcpy(src[0].path, "deck/Turbine.fst", sizeof(src[0].path));
  ys__strlcpy(src[1].path, "deck/Airfoils/Thin.dat", sizeof(src[1].path));
  for (int i = 0; i < 64; i++) {
    src[0].sha256[i] = "0123456789abcdef"[i % 16];
    src[1].sha256[i] = "fedcba9876543210"[i % 16];
  }
  js.turbine.sources._buffer = src;
  js.turbine.sources._length = js.turbine.sources._maximum = 2;
  put("fuzz_dds_job", "lead-sources", &yawsweep_Job_desc, &js);
  /* and a curved blade (another turbine: the coordinator refuses its hash) */
  double crv[YS__SEED_MAX_NODES], swp[YS__SEED_MAX_NODES], ang[YS__SEED_MAX_NODES];
  const uint32_t nn = js.turbine.node_r._length < YS__SEED_MAX_NODES ? js.turbine.node_r._length
                                                                     : YS__SEED_MAX_NODES;
  for (uint32_t i = 0; i < nn; i++) {
    crv[i] = -0.02 * js.turbine.node_r._buffer[i];
    swp[i] = 0.1;
    ang[i] = -0.02;
  }
  js.turbine.node_prebend._buffer = crv;
  js.turbine.node_sweep._buffer = swp;
  js.turbine.node_crvang._buffer = ang;
  js.turbine.node_prebend._length = js.turbine.node_sweep._length = js.turbine.node_crvang._length =
      nn;
  js.turbine.node_prebend._maximum = js.turbine.node_sweep._maximum =
      js.turbine.node_crvang._maximum = nn;
  put("fuzz_dds_job", "curved", &yawsweep_Job_desc, &js);
  js.turbine.node_prebend._buffer = js.turbine.node_sweep._buffer = js.turbine.node_crvang._buffer =
      NULL;
  js.turbine.node_prebend._length = js.turbine.node_sweep._length = js.turbine.node_crvang._length =
      0;
  js.turbine.node_prebend._maximum = js.turbine.node_sweep._maximum =
      js.turbine.node_crvang._maximum = 0;
  js.turbine.sources._buffer = NULL;
  js.turbine.sources._length = js.turbine.sources._maximum = 0;
  ys__job_sample_release(&js);
}

/* Assignment: item 5 to w1 from the lead (fits), another cut's range,
 * a yaw run with its reference. */
static void seeds_assignments(ys__cjob *j)
{
  for (int k = 0; k < 3; k++) {
    yawsweep_Assignment a;
    memset(&a, 0, sizeof(a));
    const ys__range rg = ys__cut_item(&j->cut, 5);
    ys__strlcpy(a.worker_id, YF_WORKER1, sizeof(a.worker_id));
    ys__strlcpy(a.job_id, YF_JOB_ID, sizeof(a.job_id));
    ys__strlcpy(a.coordinator_id, YF_LEAD, sizeof(a.coordinator_id));
    a.item = 5;
    a.job_hash = j->hash;
    a.seq = YF_SEQ_BASE + 500;
    a.pair_begin = rg.pair_begin;
    a.pair_end = rg.pair_end;
    a.yaw_begin = k == 1 ? 0 : rg.yaw_begin;
    a.yaw_end = k == 1 ? j->cut.n_yaw : rg.yaw_end;
    yawsweep_Cell ref = cell(1.0);
    if (k == 2) {
      a.reference._buffer = &ref;
      a.reference._length = a.reference._maximum = 1;
    }
    put("fuzz_dds_assignment",
        k == 0   ? "fits"
        : k == 1 ? "other-cut"
                 : "with-reference",
        &yawsweep_Assignment_desc, &a);
  }
}

/* Table: the header of the fuzz job's table, and one of another job. */
static void seeds_tables(ys__cjob *j)
{
  for (int k = 0; k < 2; k++) {
    yawsweep_Table t;
    memset(&t, 0, sizeof(t));
    ys__strlcpy(t.job_id, k == 0 ? YF_JOB_ID : "another", sizeof(t.job_id));
    t.content_hash = 42;
    t.job_hash = j->hash;
    t.points = j->points_total;
    t.pairs = j->n_pairs;
    t.chunk_records = 65536;
    t.n_chunks = 1;
    yawsweep_SourceFile src;
    memset(&src, 0, sizeof(src));
    ys__strlcpy(src.path, "deck/Turbine.fst", sizeof(src.path));
    memset(src.sha256, 'a', 64);
    if (k == 0) {
      t.turbine_sources._buffer = &src;
      t.turbine_sources._length = t.turbine_sources._maximum = 1;
    }
    put("fuzz_dds_table", k == 0 ? "done-elsewhere" : "other-job", &yawsweep_Table_desc, &t);
  }
}

int main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: ys_dds_seeds DIR\n");
    return 2;
  }
  dir = argv[1];
  ys__coord *c = yf_coord(0);
  ys__cjob *j = &c->jobs[0];
  seeds_results(j);
  seeds_statuses();
  seeds_progress(j);
  seeds_services(j);
  seeds_job(j);
  seeds_assignments(j);
  seeds_tables(j);
  yf_coord_reset(0);
  return 0;
}
