/* SPDX-License-Identifier: MIT */
/* Camera files in OpenCV's FileStorage YAML and ROS's camera_info YAML
 * (see camera_file.h). Host code: libyaml's document API and the heap. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera_file.h"
#include "out.h"

#if CCAL_HAVE_YAML
#include <yaml.h>

typedef struct rd {
    yaml_document_t doc;
    const char *prog, *path;
} rd;

static int err_at(const rd *r, const yaml_node_t *n, const char *what, const char *key)
{
    if (n != NULL) {
        (void)fprintf(stderr, "%s: %s:%lu: %s%s%s\n", r->prog, r->path,
                      (unsigned long)n->start_mark.line + 1, key ? key : "", key ? ": " : "", what);
    } else {
        (void)fprintf(stderr, "%s: %s: %s%s%s\n", r->prog, r->path, key ? key : "", key ? ": " : "",
                      what);
    }
    return -1;
}

/* the value of key in mapping m, or NULL */
static yaml_node_t *get_(rd *r, yaml_node_t *m, const char *key)
{
    yaml_node_pair_t *p;
    if (m == NULL || m->type != YAML_MAPPING_NODE) {
        return NULL;
    }
    for (p = m->data.mapping.pairs.start; p < m->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(&r->doc, p->key);
        if (k != NULL && k->type == YAML_SCALAR_NODE && strcmp((const char *)k->data.scalar.value, key) == 0) {
            return yaml_document_get_node(&r->doc, p->value);
        }
    }
    return NULL;
}

/* a finite number from a scalar node */
static int num_(rd *r, yaml_node_t *n, const char *key, double *v)
{
    char *end;
    const char *s;
    if (n == NULL || n->type != YAML_SCALAR_NODE) {
        return err_at(r, n, "expected a number", key);
    }
    s = (const char *)n->data.scalar.value;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(*v)) {
        return err_at(r, n, "not a finite number", key);
    }
    return 0;
}

static int int_(rd *r, yaml_node_t *n, const char *key, int *v)
{
    double d = 0;
    if (num_(r, n, key, &d) != 0) {
        return -1;
    }
    if (!(d >= 0 && d <= 1e6 && d == floor(d))) {
        return err_at(r, n, "expected a whole number from 0 to 1000000", key);
    }
    *v = (int)d;
    return 0;
}

/* a matrix {rows, cols, data} (OpenCV's !!opencv-matrix or ROS's map):
 * *count numbers into v (at most cap); rows and cols in *rows, *cols */
static int matrix_(rd *r, yaml_node_t *m, const char *key, double *v, int cap, int *rows, int *cols,
                   int *count)
{
    yaml_node_t *d = get_(r, m, "data");
    yaml_node_item_t *it;
    int n = 0;
    if (m == NULL || m->type != YAML_MAPPING_NODE) {
        return err_at(r, m, "expected a matrix (rows, cols, data)", key);
    }
    if (int_(r, get_(r, m, "rows"), key, rows) != 0 || int_(r, get_(r, m, "cols"), key, cols) != 0) {
        return -1;
    }
    if (d == NULL || d->type != YAML_SEQUENCE_NODE) {
        return err_at(r, m, "data: expected a list of numbers", key);
    }
    for (it = d->data.sequence.items.start; it < d->data.sequence.items.top; it++) {
        if (n >= cap) {
            return err_at(r, d, "too many numbers", key);
        }
        if (num_(r, yaml_document_get_node(&r->doc, *it), key, &v[n]) != 0) {
            return -1;
        }
        n++;
    }
    if (n != *rows * *cols) {
        return err_at(r, d, "data does not hold rows x cols numbers", key);
    }
    *count = n;
    return 0;
}

/* a 3-vector given as a 3x1 or 1x3 matrix */
static int vec3_(rd *r, yaml_node_t *m, const char *key, ccal_real out[3])
{
    double v[3];
    int rows = 0, cols = 0, n = 0, k;
    if (matrix_(r, m, key, v, 3, &rows, &cols, &n) != 0) {
        return -1;
    }
    if (n != 3) {
        return err_at(r, m, "expected 3 numbers", key);
    }
    for (k = 0; k < 3; k++) {
        out[k] = (ccal_real)v[k];
    }
    return 0;
}

static int model_of_(rd *r, yaml_node_t *n, ccal_lens_model *m)
{
    static const struct {
        const char *name;
        ccal_lens_model model;
    } names[] = {{"none", CCAL_LENS_NONE},         {"plumb_bob", CCAL_LENS_RADTAN},
                 {"radtan", CCAL_LENS_RADTAN},     {"rational_polynomial", CCAL_LENS_RATIONAL},
                 {"rational", CCAL_LENS_RATIONAL}, {"equidistant", CCAL_LENS_FISHEYE},
                 {"fisheye", CCAL_LENS_FISHEYE}};
    size_t k;
    if (n->type != YAML_SCALAR_NODE) {
        return err_at(r, n, "expected a model name", "distortion_model");
    }
    for (k = 0; k < sizeof names / sizeof names[0]; k++) {
        if (strcmp((const char *)n->data.scalar.value, names[k].name) == 0) {
            *m = names[k].model;
            return 0;
        }
    }
    return err_at(r, n, "unknown model (none, plumb_bob, rational_polynomial, equidistant)",
                  "distortion_model");
}

/* the whole file, NUL-terminated */
static char *slurp_(const char *prog, const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t cap = 0, n = 0;
    if (f == NULL) {
        (void)fprintf(stderr, "%s: %s: %s\n", prog, path, strerror(errno));
        return NULL;
    }
    for (;;) {
        size_t got;
        if (n + 4096 + 1 > cap) {
            char *nb;
            if (cap > ((size_t)64 << 20)) {
                (void)fprintf(stderr, "%s: %s: larger than 64 MiB\n", prog, path);
                free(buf);
                (void)fclose(f);
                return NULL;
            }
            nb = realloc(buf, cap * 2 + 8192);
            if (nb == NULL) {
                (void)fprintf(stderr, "%s: %s: out of memory\n", prog, path);
                free(buf);
                (void)fclose(f);
                return NULL;
            }
            buf = nb;
            cap = cap * 2 + 8192;
        }
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) {
            break;
        }
    }
    if (ferror(f)) {
        (void)fprintf(stderr, "%s: %s: read error\n", prog, path);
        free(buf);
        (void)fclose(f);
        return NULL;
    }
    (void)fclose(f);
    buf[n] = '\0';
    *len = n;
    return buf;
}

int camfile_read(camfile *out, const char *prog, const char *path)
{
    size_t len = 0;
    char *buf = slurp_(prog, path, &len);
    int rc;
    if (buf == NULL) {
        memset(out, 0, sizeof *out);
        return -1;
    }
    rc = camfile_parse(out, prog, path, buf, len);
    free(buf);
    return rc;
}

int camfile_parse(camfile *out, const char *prog, const char *path, char *buf, size_t len)
{
    yaml_parser_t parser;
    rd r;
    yaml_node_t *root, *n, *rv, *tv;
    double K[9], D[16];
    int rows = 0, cols = 0, nd = 0, rc = -1, k;
    ccal_camera_prep prep;
    ccal_lens_model model = CCAL_LENS_NONE;
    int have_model = 0;
    memset(out, 0, sizeof *out);
    if (len >= 6 && strncmp(buf, "%YAML:", 6) == 0) {
        buf[0] = '#'; /* OpenCV's first line is not YAML 1.1 syntax */
    }
    r.prog = prog;
    r.path = path;
    if (!yaml_parser_initialize(&parser)) {
        (void)fprintf(stderr, "%s: out of memory\n", prog);
        return -1;
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, len);
    if (!yaml_parser_load(&parser, &r.doc)) {
        (void)fprintf(stderr, "%s: %s:%lu: not YAML: %s\n", prog, path,
                      (unsigned long)parser.problem_mark.line + 1,
                      parser.problem ? parser.problem : "parse error");
        yaml_parser_delete(&parser);
        return -1;
    }
    root = yaml_document_get_root_node(&r.doc);
    if (root == NULL || root->type != YAML_MAPPING_NODE) {
        (void)err_at(&r, root, "expected a mapping of keys (image_width, camera_matrix, ...)", NULL);
        goto done;
    }
    if (int_(&r, get_(&r, root, "image_width"), "image_width", &out->cam.width) != 0 ||
        int_(&r, get_(&r, root, "image_height"), "image_height", &out->cam.height) != 0) {
        goto done;
    }
    n = get_(&r, root, "camera_matrix");
    if (n == NULL) {
        (void)err_at(&r, root, "missing", "camera_matrix");
        goto done;
    }
    if (matrix_(&r, n, "camera_matrix", K, 9, &rows, &cols, &k) != 0) {
        goto done;
    }
    if (rows != 3 || cols != 3) {
        (void)err_at(&r, n, "expected a 3 x 3 matrix", "camera_matrix");
        goto done;
    }
    if (K[1] != 0 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1 || !(K[0] > 0) || !(K[4] > 0)) {
        (void)err_at(&r, n, "expected [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0 (no skew)", "camera_matrix");
        goto done;
    }
    out->cam.f = (ccal_real)K[0];
    out->cam.p = (ccal_real)(K[4] / K[0]);
    out->cam.cu = (ccal_real)K[2];
    out->cam.cv = (ccal_real)K[5];
    n = get_(&r, root, "distortion_model");
    if (n != NULL) {
        if (model_of_(&r, n, &model) != 0) {
            goto done;
        }
        have_model = 1;
    }
    n = get_(&r, root, "distortion_coefficients");
    if (n != NULL) {
        if (matrix_(&r, n, "distortion_coefficients", D, 16, &rows, &cols, &nd) != 0) {
            goto done;
        }
        if (rows != 1 && cols != 1) {
            (void)err_at(&r, n, "expected one row or one column", "distortion_coefficients");
            goto done;
        }
    } else if (have_model && model != CCAL_LENS_NONE) {
        (void)err_at(&r, root, "missing (the model needs coefficients)", "distortion_coefficients");
        goto done;
    }
    if (!have_model) {
        model = nd == 0 ? CCAL_LENS_NONE : (nd == 4 || nd == 5) ? CCAL_LENS_RADTAN
                                        : nd == 8 ? CCAL_LENS_RATIONAL : (ccal_lens_model)-1;
        if ((int)model < 0) {
            (void)err_at(&r, n, "0, 4, 5 or 8 coefficients without a distortion_model",
                         "distortion_coefficients");
            goto done;
        }
    }
    {
        const int need = ccal_lens_ncoef(model);
        /* OpenCV's radtan may leave k3 out; every other model has its count */
        if (!(nd == need || (model == CCAL_LENS_RADTAN && nd == 4) ||
              (model == CCAL_LENS_NONE && nd > 0 && nd <= 16))) {
            (void)err_at(&r, n ? n : root, "the number of coefficients does not fit the model",
                         "distortion_coefficients");
            goto done;
        }
        out->cam.lens.model = model;
        for (k = 0; k < nd && k < need; k++) {
            out->cam.lens.k[k] = (ccal_real)D[k];
        }
        if (model == CCAL_LENS_RADTAN) {
            /* five zeros are how OpenCV and ROS write an ideal pinhole */
            int zero = 1;
            for (k = 0; k < nd; k++) {
                zero = zero && D[k] == 0;
            }
            if (zero) {
                out->cam.lens.model = CCAL_LENS_NONE;
            }
        }
        if (model == CCAL_LENS_NONE) {
            for (k = 0; k < nd; k++) {
                if (D[k] != 0) {
                    (void)err_at(&r, n, "non-zero coefficients with distortion_model none",
                                 "distortion_coefficients");
                    goto done;
                }
            }
        }
    }
    rv = get_(&r, root, "rvec");
    tv = get_(&r, root, "tvec");
    if ((rv == NULL) != (tv == NULL)) {
        (void)err_at(&r, rv ? rv : tv, "rvec and tvec come together", rv ? "tvec" : "rvec");
        goto done;
    }
    if (rv != NULL) {
        if (vec3_(&r, rv, "rvec", out->cam.r) != 0 || vec3_(&r, tv, "tvec", out->cam.t) != 0) {
            goto done;
        }
        out->has_pose = 1;
    }
    n = get_(&r, root, "camera_name");
    if (n != NULL && n->type == YAML_SCALAR_NODE) {
        (void)snprintf(out->name, sizeof out->name, "%s", (const char *)n->data.scalar.value);
    }
    switch (ccal_camera_prepare(&prep, &out->cam)) {
    case CCAL_OK:
        rc = 0;
        break;
    case CCAL_E_RANGE:
        (void)err_at(&r, get_(&r, root, "distortion_coefficients"),
                     "the lens folds back at once (no valid radius)", "distortion_coefficients");
        break;
    default:
        (void)err_at(&r, root, "not a camera the library accepts", NULL);
        break;
    }
done:
    yaml_document_delete(&r.doc);
    yaml_parser_delete(&parser);
    return rc;
}

#else /* built without libyaml (a cross build): camera files cannot be read */
int camfile_parse(camfile *out, const char *prog, const char *path, char *buf, size_t len)
{
    (void)buf;
    (void)len;
    memset(out, 0, sizeof *out);
    (void)fprintf(stderr, "%s: %s: this build has no YAML reader (libyaml was not found)\n", prog, path);
    return -1;
}

int camfile_read(camfile *out, const char *prog, const char *path)
{
    return camfile_parse(out, prog, path, NULL, 0);
}
#endif

/* one matrix; OpenCV's with its tag and element type */
static void put_matrix_(FILE *f, camfile_format fmt, const char *key, const double *v, int rows, int cols)
{
    int k;
    if (fmt == CAMFILE_OPENCV) {
        (void)fprintf(f, "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ ", key, rows,
                      cols);
    } else {
        (void)fprintf(f, "%s:\n  rows: %d\n  cols: %d\n  data: [", key, rows, cols);
    }
    for (k = 0; k < rows * cols; k++) {
        (void)fprintf(f, "%s", k ? ", " : "");
        tool_jnum(f, v[k]);
    }
    (void)fprintf(f, fmt == CAMFILE_OPENCV ? " ]\n" : "]\n");
}

int camfile_write(const camfile *cf, camfile_format format, const char *prog, const char *path)
{
    static const char *ros_model[4] = {"plumb_bob", "plumb_bob", "rational_polynomial", "equidistant"};
    static const char *cv_model[4] = {"none", "plumb_bob", "rational_polynomial", "equidistant"};
    const ccal_camera *c = &cf->cam;
    const int to_stdout = strcmp(path, "-") == 0;
    FILE *f = to_stdout ? stdout : fopen(path, "w");
    double K[9], D[CCAL_LENS_NK], v[12];
    int nd = ccal_lens_ncoef(c->lens.model), k;
    if (f == NULL) {
        (void)fprintf(stderr, "%s: %s: %s\n", prog, path, strerror(errno));
        return -1;
    }
    if (nd < 0) {
        nd = 0;
    }
    memset(K, 0, sizeof K);
    K[0] = (double)c->f;
    K[2] = (double)c->cu;
    K[4] = (double)c->f * (double)c->p;
    K[5] = (double)c->cv;
    K[8] = 1;
    for (k = 0; k < nd; k++) {
        D[k] = (double)c->lens.k[k];
    }
    if (c->lens.model == CCAL_LENS_NONE) {
        nd = 5; /* five zeros: what OpenCV and ROS expect of a pinhole */
        memset(D, 0, sizeof D);
    }
    if (format == CAMFILE_OPENCV) {
        (void)fprintf(f, "%%YAML:1.0\n---\n");
    }
    (void)fprintf(f, "image_width: %d\nimage_height: %d\n", c->width, c->height);
    if (format == CAMFILE_ROS) {
        (void)fprintf(f, "camera_name: ");
        tool_jstr(f, cf->name[0] ? cf->name : "camera");
        (void)fprintf(f, "\n");
    }
    put_matrix_(f, format, "camera_matrix", K, 3, 3);
    (void)fprintf(f, "distortion_model: %s\n",
                  (format == CAMFILE_ROS ? ros_model : cv_model)[(int)c->lens.model]);
    put_matrix_(f, format, "distortion_coefficients", D, 1, nd);
    if (format == CAMFILE_ROS) {
        memset(v, 0, sizeof v);
        v[0] = v[4] = v[8] = 1;
        put_matrix_(f, format, "rectification_matrix", v, 3, 3);
        memset(v, 0, sizeof v);
        v[0] = K[0];
        v[2] = K[2];
        v[5] = K[4];
        v[6] = K[5];
        v[10] = 1;
        put_matrix_(f, format, "projection_matrix", v, 3, 4);
    }
    if (cf->has_pose) {
        for (k = 0; k < 3; k++) {
            v[k] = (double)c->r[k];
            v[3 + k] = (double)c->t[k];
        }
        put_matrix_(f, format, "rvec", v, 3, 1);
        put_matrix_(f, format, "tvec", v + 3, 3, 1);
    }
    if (to_stdout) {
        return fflush(f) == 0 && !ferror(f) ? 0 : (fprintf(stderr, "%s: writing standard output\n", prog), -1);
    }
    return tool_close_written(f, prog, path);
}
