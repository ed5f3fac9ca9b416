/* Embree 3 side of the limn ray-tracing benchmark (benches/trace.rs).
 *
 * Reads the scene limn writes with `cargo bench --bench trace -- --mesh-out FILE`
 * (identical triangles, camera and light), builds an Embree BVH, traces WIDTH x HEIGHT
 * primary rays with rtcIntersect1 and one shadow ray per hit with rtcOccluded1 on all
 * cores (pthreads, rows handed out by an atomic counter), and prints the same figures.
 *
 * usage: trace SCENE [medium|high] [robust]
 */
#define _POSIX_C_SOURCE 200809L
#include <embree3/rtcore.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Timed repetitions (best wall time reported); TRACE_REPETITIONS overrides. */
static int repetitions = 5;

typedef struct { float x, y, z; } vec3;

static uint32_t width, height, vertex_count, triangle_count;
static vec3 eye, base, du, dv, to_light;
static RTCScene scene;
static atomic_uint next_row;

typedef struct { uint64_t rays, hits, shadowed; } counts;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void die(const char *msg) {
  fprintf(stderr, "trace: %s\n", msg);
  exit(2);
}

static void read_exact(FILE *f, void *dst, size_t bytes) {
  if (fread(dst, 1, bytes, f) != bytes) die("scene file is truncated");
}

/* Ray setup mirrors trace.rs: dir = base + (x + 0.5) du + (y + 0.5) dv, computed in the
 * same order in single precision (compiled with -ffp-contract=off: no fused multiply-add). */
static void *trace_rows(void *arg) {
  counts *c = (counts *)arg;
  memset(c, 0, sizeof *c);
  struct RTCIntersectContext ctx;
  for (;;) {
    unsigned y = atomic_fetch_add(&next_row, 1);
    if (y >= height) break;
    for (unsigned x = 0; x < width; x++) {
      float fx = (float)x + 0.5f, fy = (float)y + 0.5f;
      struct RTCRayHit rh;
      rh.ray.org_x = eye.x; rh.ray.org_y = eye.y; rh.ray.org_z = eye.z;
      rh.ray.dir_x = base.x + fx * du.x + fy * dv.x;
      rh.ray.dir_y = base.y + fx * du.y + fy * dv.y;
      rh.ray.dir_z = base.z + fx * du.z + fy * dv.z;
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = INFINITY;
      rh.ray.mask = 0xffffffff;
      rh.ray.flags = 0;
      rh.ray.time = 0.0f;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcInitIntersectContext(&ctx);
      rtcIntersect1(scene, &ctx, &rh);
      c->rays++;
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      c->hits++;
      /* The usual Embree-tutorial shadow ray: from o + t d with a small tnear. */
      struct RTCRay s;
      s.org_x = rh.ray.org_x + rh.ray.tfar * rh.ray.dir_x;
      s.org_y = rh.ray.org_y + rh.ray.tfar * rh.ray.dir_y;
      s.org_z = rh.ray.org_z + rh.ray.tfar * rh.ray.dir_z;
      s.dir_x = to_light.x; s.dir_y = to_light.y; s.dir_z = to_light.z;
      s.tnear = 1e-4f;
      s.tfar = INFINITY;
      s.mask = 0xffffffff;
      s.flags = 0;
      s.time = 0.0f;
      rtcInitIntersectContext(&ctx);
      rtcOccluded1(scene, &ctx, &s);
      c->rays++;
      if (s.tfar < 0.0f) c->shadowed++; /* Embree sets tfar = -inf when occluded */
    }
  }
  return NULL;
}

int main(int argc, char **argv) {
  if (argc < 2) die("usage: trace SCENE [medium|high] [robust]");
  enum RTCBuildQuality quality = RTC_BUILD_QUALITY_MEDIUM;
  int robust = 0;
  for (int i = 2; i < argc; i++) {
    if (!strcmp(argv[i], "high")) quality = RTC_BUILD_QUALITY_HIGH;
    else if (!strcmp(argv[i], "medium")) quality = RTC_BUILD_QUALITY_MEDIUM;
    else if (!strcmp(argv[i], "robust")) robust = 1;
    else die("unknown option (expected medium, high or robust)");
  }

  const char *reps = getenv("TRACE_REPETITIONS");
  if (reps && atoi(reps) > 0) repetitions = atoi(reps);

  FILE *f = fopen(argv[1], "rb");
  if (!f) die("cannot open the scene file");
  char magic[8];
  read_exact(f, magic, 8);
  if (memcmp(magic, "LIMNTRC1", 8)) die("not a limn trace scene (bad magic)");
  uint32_t header[4];
  read_exact(f, header, sizeof header);
  width = header[0]; height = header[1];
  vertex_count = header[2]; triangle_count = header[3];
  vec3 camera[5];
  read_exact(f, camera, sizeof camera);
  eye = camera[0]; base = camera[1]; du = camera[2]; dv = camera[3]; to_light = camera[4];

  RTCDevice device = rtcNewDevice(NULL);
  if (!device) die("rtcNewDevice failed");
  scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, quality);
  rtcSetSceneFlags(scene, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(geom, quality);
  float *vertices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                            RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertex_count);
  unsigned *indices = rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                              RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                              triangle_count);
  read_exact(f, vertices, (size_t)vertex_count * 3 * sizeof(float));
  read_exact(f, indices, (size_t)triangle_count * 3 * sizeof(unsigned));
  fclose(f);
  for (size_t i = 0; i < (size_t)triangle_count * 3; i++)
    if (indices[i] >= vertex_count) die("triangle index out of range");

  double t0 = now();
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  double build = now() - t0;

  long threads = sysconf(_SC_NPROCESSORS_ONLN);
  const char *nthreads = getenv("TRACE_THREADS"); /* like RAYON_NUM_THREADS on the Rust side */
  if (nthreads && atoi(nthreads) > 0) threads = atoi(nthreads);
  if (threads < 1) threads = 1;
  pthread_t *pool = malloc(sizeof(pthread_t) * threads);
  counts *per = malloc(sizeof(counts) * threads);
  double best = INFINITY;
  counts total = {0, 0, 0};
  clock_t cpu_start = clock(); /* process CPU time, all threads */
  for (int rep = 0; rep < repetitions; rep++) {
    atomic_store(&next_row, 0);
    double start = now();
    for (long i = 0; i < threads; i++) pthread_create(&pool[i], NULL, trace_rows, &per[i]);
    for (long i = 0; i < threads; i++) pthread_join(pool[i], NULL);
    double elapsed = now() - start;
    if (elapsed < best) best = elapsed;
    memset(&total, 0, sizeof total);
    for (long i = 0; i < threads; i++) {
      total.rays += per[i].rays;
      total.hits += per[i].hits;
      total.shadowed += per[i].shadowed;
    }
  }
  double cpu = (double)(clock() - cpu_start) / CLOCKS_PER_SEC / repetitions;
  printf("%-8s build %8.1f ms   trace %8.1f ms   rays %llu   hits %llu   shadowed %llu   "
         "cpu %8.1f ms   %6.2f Mrays/cpu-s   %6.2f Mrays/s\n",
         robust ? "embree-r" : "embree", build * 1e3, best * 1e3,
         (unsigned long long)total.rays, (unsigned long long)total.hits,
         (unsigned long long)total.shadowed, cpu * 1e3, total.rays / cpu / 1e6,
         total.rays / best / 1e6);
  printf("embree: %s build quality, %s, %ld threads\n",
         quality == RTC_BUILD_QUALITY_HIGH ? "high" : "medium",
         robust ? "RTC_SCENE_FLAG_ROBUST" : "default flags", threads);
  free(pool);
  free(per);
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  return 0;
}
