/*
 * volpack_bench: VolPack's shear-warp time per frame on brainsmall.den at a 256x256 image,
 * the reference our renderers are compared with (scripts/bench_golden_vs_volpack.sh).
 *
 * Set-up follows VolPack's example programs (makevolume.c, makeoctree.c, classifyvolume.c,
 * rendervolume.c and volume.h in /usr/share/doc/libvolpack1-dev/examples): the same voxel
 * layout (13-bit normal, density, gradient), the same classification ramps, material, light,
 * depth cueing and opacity thresholds, but the image is 256x256 VP_LUMINANCE and the volume
 * is built in memory from the .den file rather than loaded from .rv/.oct/.cv files.
 *
 *   volpack_bench [--mode classified|raw] [--repeat K] [--out image.pgm] [--identity] [den]
 *
 *   --mode classified  vpClassifyVolume once, then vpRenderClassifiedVolume K times
 *                      (the examples' "rendervolume -classified": VolPack's fastest path)
 *   --mode raw         vpCreateMinMaxOctree once, then vpRenderRawVolume K times
 *                      (the examples' "rendervolume -octree": classification every frame)
 *   --identity         no rotation (view along +z) instead of the examples' view
 *                      vpRotate(Y, 130), vpRotate(X, -15)
 *
 * Prints one JSON line on stdout. render_wall_s is the median of the K render calls, each timed
 * with CLOCK_MONOTONIC; it excludes loading, volume set-up, classification / octree building
 * and the shading table (computed once, the view being fixed); those are in load_s, setup_s
 * and shade_table_s. Exit 0 on success, 1 on a VolPack or I/O failure, 2 on bad usage.
 */
#define _POSIX_C_SOURCE 200809L

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <volpack.h>

#define DEFAULT_DEN "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"

/* Voxel layout, as volume.h. */
typedef struct {
  short normal;           /* encoded surface normal vector */
  unsigned char density;  /* original density */
  unsigned char gradient; /* original gradient magnitude */
} RawVoxel;

#define BYTES_PER_VOXEL sizeof(RawVoxel)
#define VOXEL_FIELDS 3
#define SHADE_FIELDS 2
#define CLSFY_FIELDS 2

#define NORMAL_FIELD 0
#define NORMAL_OFFSET offsetof(RawVoxel, normal)
#define NORMAL_SIZE sizeof(short)
#define NORMAL_MAX VP_NORM_MAX

#define DENSITY_FIELD 1
#define DENSITY_OFFSET offsetof(RawVoxel, density)
#define DENSITY_SIZE sizeof(unsigned char)
#define DENSITY_MAX 255

#define GRADIENT_FIELD 2
#define GRADIENT_OFFSET offsetof(RawVoxel, gradient)
#define GRADIENT_SIZE sizeof(unsigned char)
#define GRADIENT_MAX VP_GRAD_MAX

#define DENSITY_PARAM 0
#define OCTREE_DENSITY_THRESH 4
#define GRADIENT_PARAM 1
#define OCTREE_GRADIENT_THRESH 4
#define OCTREE_BASE_NODE_SIZE 4

#define DENSITY_RAMP_POINTS 3
static int DensityRampX[] = {0, 24, 255};
static float DensityRampY[] = {0.0f, 1.0f, 1.0f};

#define GRADIENT_RAMP_POINTS 4
static int GradientRampX[] = {0, 5, 20, 221};
static float GradientRampY[] = {0.0f, 0.0f, 1.0f, 1.0f};

#define IMAGE_SIZE 256

static vpContext* vpc;

/* Every VolPack call goes through this: on failure, name the call and VolPack's message. */
#define VP_CHECK(call)                                                        \
  do {                                                                        \
    if ((call) != VP_OK) {                                                    \
      fprintf(stderr, "volpack_bench: %s failed: VolPack error: %s\n", #call, \
              vpGetErrorString(vpGetError(vpc)));                             \
      exit(1);                                                                \
    }                                                                         \
  } while (0)

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- .den reader (the logic of the examples' denfile.c read_den) ---- */

#define MAP_CUR_VERSION 1           /* current version */
#define MAP_CUR_VERSION_SWAB 0x0100 /* byte-swapped current version */

static int read_shorts(FILE* fp, short* buf, int n, int swap) {
  if (fread(buf, sizeof(short), (size_t)n, fp) != (size_t)n) return 0;
  if (swap)
    for (int i = 0; i < n; i++) {
      unsigned short u = (unsigned short)buf[i];
      buf[i] = (short)(unsigned short)((u >> 8) | (u << 8));
    }
  return 1;
}

static int read_int32(FILE* fp, int* v, int swap) {
  unsigned char b[4];
  if (fread(b, 1, 4, fp) != 4) return 0;
  unsigned int u;
  if (swap)
    u = ((unsigned)b[3]) | ((unsigned)b[2] << 8) | ((unsigned)b[1] << 16) | ((unsigned)b[0] << 24);
  else
    memcpy(&u, b, 4);
  *v = (int)u;
  return 1;
}

/* Returns the densities (malloc'd) and the dimensions, or NULL after a message on stderr. */
static unsigned char* read_den(const char* path, int* xlen, int* ylen, int* zlen) {
  FILE* fp = fopen(path, "rb");
  if (!fp) {
    fprintf(stderr, "volpack_bench: cannot open %s\n", path);
    return NULL;
  }
  short version;
  if (!read_shorts(fp, &version, 1, 0)) {
    fprintf(stderr, "volpack_bench: read failed on %s (empty file?)\n", path);
    fclose(fp);
    return NULL;
  }
  int swap;
  if (version == MAP_CUR_VERSION)
    swap = 0;
  else if (version == MAP_CUR_VERSION_SWAB)
    swap = 1;
  else {
    fprintf(stderr, "volpack_bench: %s is not a .den density file\n", path);
    fclose(fp);
    return NULL;
  }
  /* orig_min, orig_max, orig_len, extr_min, extr_max, extr_len, map_min, map_max, map_len */
  short hdr[9][3], warps;
  int length;
  int ok = 1;
  for (int i = 0; i < 9 && ok; i++) ok = read_shorts(fp, hdr[i], 3, swap);
  ok = ok && read_shorts(fp, &warps, 1, swap) && read_int32(fp, &length, swap);
  if (!ok) {
    fprintf(stderr, "volpack_bench: read failed on %s (truncated header?)\n", path);
    fclose(fp);
    return NULL;
  }
  const short* len = hdr[8];
  if (len[0] <= 0 || len[1] <= 0 || len[2] <= 0 || (long)length != (long)len[0] * len[1] * len[2]) {
    fprintf(stderr, "volpack_bench: %s has an inconsistent header (%d x %d x %d, length %d)\n",
            path, len[0], len[1], len[2], length);
    fclose(fp);
    return NULL;
  }
  unsigned char* data = malloc((size_t)length);
  if (!data) {
    fprintf(stderr, "volpack_bench: out of memory\n");
    fclose(fp);
    return NULL;
  }
  if (fread(data, 1, (size_t)length, fp) != (size_t)length) {
    fprintf(stderr, "volpack_bench: read failed on %s (truncated data?)\n", path);
    free(data);
    fclose(fp);
    return NULL;
  }
  fclose(fp);
  *xlen = len[0];
  *ylen = len[1];
  *zlen = len[2];
  return data;
}

/* ---- output ---- */

static int write_pgm(const char* path, const unsigned char* img, int w, int h) {
  FILE* fp = fopen(path, "wb");
  if (!fp) {
    fprintf(stderr, "volpack_bench: cannot open %s for writing\n", path);
    return 0;
  }
  int ok = fprintf(fp, "P5\n%d %d\n255\n", w, h) > 0 &&
           fwrite(img, 1, (size_t)w * h, fp) == (size_t)w * h;
  ok = (fclose(fp) == 0) && ok;
  if (!ok) fprintf(stderr, "volpack_bench: write failed on %s\n", path);
  return ok;
}

static int cmp_double(const void* a, const void* b) {
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static void usage(FILE* fp) {
  fprintf(fp,
          "usage: volpack_bench [--mode classified|raw] [--repeat K] [--out image.pgm] "
          "[--identity] [den path]\n"
          "  default den path: " DEFAULT_DEN
          "\n"
          "  prints one JSON line; render_wall_s is the median seconds per frame of K renders\n");
}

int main(int argc, char** argv) {
  const char *mode = "classified", *out = NULL, *den = DEFAULT_DEN;
  int repeat = 1, identity = 0, have_path = 0;

  for (int i = 1; i < argc; i++) {
    const char* a = argv[i];
    if (!strcmp(a, "--mode") && i + 1 < argc) {
      mode = argv[++i];
      if (strcmp(mode, "classified") && strcmp(mode, "raw")) {
        fprintf(stderr, "volpack_bench: --mode takes classified or raw, got '%s'\n", mode);
        return 2;
      }
    } else if (!strcmp(a, "--repeat") && i + 1 < argc) {
      char* end;
      long k = strtol(argv[++i], &end, 10);
      if (*argv[i] == '\0' || *end != '\0' || k < 1 || k > 100000) {
        fprintf(stderr, "volpack_bench: --repeat takes an integer in 1..100000, got '%s'\n",
                argv[i]);
        return 2;
      }
      repeat = (int)k;
    } else if (!strcmp(a, "--out") && i + 1 < argc) {
      out = argv[++i];
    } else if (!strcmp(a, "--identity")) {
      identity = 1;
    } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    } else if (a[0] != '-' && !have_path) {
      den = a;
      have_path = 1;
    } else {
      fprintf(stderr, "volpack_bench: unexpected argument '%s'\n", a);
      usage(stderr);
      return 2;
    }
  }
  int classified = !strcmp(mode, "classified");

  /* Load the densities. */
  double t_load0 = now_s();
  int xlen, ylen, zlen;
  unsigned char* density = read_den(den, &xlen, &ylen, &zlen);
  if (!density) return 1;
  double load_s = now_s() - t_load0;

  /* Volume set-up (makevolume.c). */
  double t_setup0 = now_s();
  vpc = vpCreateContext();
  if (!vpc) {
    fprintf(stderr, "volpack_bench: vpCreateContext failed\n");
    return 1;
  }
  int density_size = xlen * ylen * zlen;
  int volume_size = density_size * (int)BYTES_PER_VOXEL;
  RawVoxel* volume = malloc((size_t)volume_size);
  unsigned char* image = calloc((size_t)IMAGE_SIZE * IMAGE_SIZE, 1);
  if (!volume || !image) {
    fprintf(stderr, "volpack_bench: out of memory\n");
    return 1;
  }
  VP_CHECK(vpSetVolumeSize(vpc, xlen, ylen, zlen));
  VP_CHECK(vpSetVoxelSize(vpc, BYTES_PER_VOXEL, VOXEL_FIELDS, SHADE_FIELDS, CLSFY_FIELDS));
  VP_CHECK(vpSetVoxelField(vpc, NORMAL_FIELD, NORMAL_SIZE, NORMAL_OFFSET, NORMAL_MAX));
  VP_CHECK(vpSetVoxelField(vpc, DENSITY_FIELD, DENSITY_SIZE, DENSITY_OFFSET, DENSITY_MAX));
  VP_CHECK(vpSetVoxelField(vpc, GRADIENT_FIELD, GRADIENT_SIZE, GRADIENT_OFFSET, GRADIENT_MAX));
  VP_CHECK(vpSetRawVoxels(vpc, volume, volume_size, BYTES_PER_VOXEL, xlen * BYTES_PER_VOXEL,
                          ylen * xlen * BYTES_PER_VOXEL));
  VP_CHECK(
      vpVolumeNormals(vpc, density, density_size, DENSITY_FIELD, GRADIENT_FIELD, NORMAL_FIELD));

  /* Classification function (classifyvolume.c, rendervolume.c). */
  static float density_ramp[DENSITY_MAX + 1];
  static float gradient_ramp[GRADIENT_MAX + 1];
  vpResult rc =
      vpRamp(density_ramp, sizeof(float), DENSITY_RAMP_POINTS, DensityRampX, DensityRampY);
  if (rc == VP_OK)
    rc = vpRamp(gradient_ramp, sizeof(float), GRADIENT_RAMP_POINTS, GradientRampX, GradientRampY);
  if (rc != VP_OK) {
    fprintf(stderr, "volpack_bench: vpRamp failed: VolPack error: %s\n", vpGetErrorString(rc));
    return 1;
  }
  VP_CHECK(
      vpSetClassifierTable(vpc, DENSITY_PARAM, DENSITY_FIELD, density_ramp, sizeof(density_ramp)));
  VP_CHECK(vpSetClassifierTable(vpc, GRADIENT_PARAM, GRADIENT_FIELD, gradient_ramp,
                                sizeof(gradient_ramp)));
  VP_CHECK(vpSetd(vpc, VP_MIN_VOXEL_OPACITY, 0.05));

  if (classified) {
    /* Preclassified, run-length encoded volume (classifyvolume.c without -octree). */
    VP_CHECK(vpClassifyVolume(vpc));
  } else {
    /* Min-max octree for vpRenderRawVolume (makeoctree.c). */
    VP_CHECK(vpMinMaxOctreeThreshold(vpc, DENSITY_PARAM, OCTREE_DENSITY_THRESH));
    VP_CHECK(vpMinMaxOctreeThreshold(vpc, GRADIENT_PARAM, OCTREE_GRADIENT_THRESH));
    VP_CHECK(vpCreateMinMaxOctree(vpc, 0, OCTREE_BASE_NODE_SIZE));
  }

  /* Shading (rendervolume.c). */
  static float shade_table[NORMAL_MAX + 1];
  VP_CHECK(
      vpSetLookupShader(vpc, 1, 1, NORMAL_FIELD, shade_table, sizeof(shade_table), 0, NULL, 0));
  VP_CHECK(vpSetMaterial(vpc, VP_MATERIAL0, VP_AMBIENT, VP_BOTH_SIDES, 0.18, 0.18, 0.18));
  VP_CHECK(vpSetMaterial(vpc, VP_MATERIAL0, VP_DIFFUSE, VP_BOTH_SIDES, 0.35, 0.35, 0.35));
  VP_CHECK(vpSetMaterial(vpc, VP_MATERIAL0, VP_SPECULAR, VP_BOTH_SIDES, 0.39, 0.39, 0.39));
  VP_CHECK(vpSetMaterial(vpc, VP_MATERIAL0, VP_SHINYNESS, VP_BOTH_SIDES, 10.0, 0.0, 0.0));
  VP_CHECK(vpSetLight(vpc, VP_LIGHT0, VP_DIRECTION, 0.3, 0.3, 1.0));
  VP_CHECK(vpSetLight(vpc, VP_LIGHT0, VP_COLOR, 1.0, 1.0, 1.0));
  VP_CHECK(vpEnable(vpc, VP_LIGHT0, 1));
  VP_CHECK(vpSetDepthCueing(vpc, 1.4, 1.5));
  VP_CHECK(vpEnable(vpc, VP_DEPTH_CUE, 1));

  /* View (rendervolume.c), or none. */
  VP_CHECK(vpSeti(vpc, VP_CONCAT_MODE, VP_CONCAT_LEFT));
  VP_CHECK(vpCurrentMatrix(vpc, VP_MODEL));
  VP_CHECK(vpIdentityMatrix(vpc));
  if (!identity) {
    VP_CHECK(vpRotate(vpc, VP_Y_AXIS, 130.0));
    VP_CHECK(vpRotate(vpc, VP_X_AXIS, -15.0));
  }
  VP_CHECK(vpCurrentMatrix(vpc, VP_PROJECT));
  VP_CHECK(vpIdentityMatrix(vpc));
  VP_CHECK(vpWindow(vpc, VP_PARALLEL, -0.5, 0.5, -0.5, 0.5, -0.5, 0.5));
  VP_CHECK(vpCurrentMatrix(vpc, VP_MODEL));

  VP_CHECK(vpSetImage(vpc, image, IMAGE_SIZE, IMAGE_SIZE, IMAGE_SIZE, VP_LUMINANCE));
  VP_CHECK(vpSetd(vpc, VP_MAX_RAY_OPACITY, 0.95));

  /* The view is fixed, so the shading table is computed once (rendervolume.c does it per
     frame because its movie rotates). */
  double setup_s = now_s() - t_setup0;
  double t_shade0 = now_s();
  VP_CHECK(vpShadeTable(vpc));
  double shade_table_s = now_s() - t_shade0;

  /* The timed renders. */
  double* times = malloc(sizeof(double) * (size_t)repeat);
  if (!times) {
    fprintf(stderr, "volpack_bench: out of memory\n");
    return 1;
  }
  for (int r = 0; r < repeat; r++) {
    double t0 = now_s();
    if (classified)
      VP_CHECK(vpRenderClassifiedVolume(vpc));
    else
      VP_CHECK(vpRenderRawVolume(vpc));
    times[r] = now_s() - t0;
  }
  qsort(times, (size_t)repeat, sizeof(double), cmp_double);
  int m = repeat / 2;
  double median = repeat % 2 ? times[m] : 0.5 * (times[m - 1] + times[m]);
  double min_s = times[0], max_s = times[repeat - 1];

  double sum = 0;
  for (int i = 0; i < IMAGE_SIZE * IMAGE_SIZE; i++) sum += image[i];

  if (out && !write_pgm(out, image, IMAGE_SIZE, IMAGE_SIZE)) return 1;

  printf(
      "{\"renderer\":\"volpack\",\"mode\":\"%s\",\"image\":%d,\"repeat\":%d,"
      "\"render_wall_s\":%.9f,\"min_s\":%.9f,\"max_s\":%.9f,\"setup_s\":%.9f,"
      "\"shade_table_s\":%.9f,\"load_s\":%.9f,\"view\":\"%s\",\"volume_dims\":[%d,%d,%d],"
      "\"image_mean\":%.3f}\n",
      mode, IMAGE_SIZE, repeat, median, min_s, max_s, setup_s, shade_table_s, load_s,
      identity ? "identity" : "examples", xlen, ylen, zlen, sum / (IMAGE_SIZE * IMAGE_SIZE));

  free(times);
  vpDestroyContext(vpc);
  free(volume);
  free(image);
  free(density);
  return 0;
}
