// SPDX-License-Identifier: MIT
// The peer's side of the benchmark, compiled against Debian's
// libopencv-dev (built only when meson finds opencv4 and a C++ compiler):
// the OpenCV 4 calls that do what ccal-bench's cases do, on the same data
// files, K times each, so that scripts/bench.sh counts both programs alike
// under callgrind (the instructions of a run with K calls less those of a
// run with one, over K - 1). OpenCV's own thread pool is switched off
// (cv::setNumThreads(0)) so that every instruction runs in one thread, as
// cornercal's do. Each case prints what scripts/bench.sh compares: a RESULT
// line with the parameters ccal-bench prints for the same case, or a CHECK
// line (the answer against the data's truth).
// A host program: it uses OpenCV's containers and so the heap.
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

// a bench/data CSV: the comment lines ('#') and the numeric rows (the
// column-name line skipped)
struct Table {
    std::vector<std::string> comments;
    std::vector<std::vector<double>> rows;
};

Table read_table(const std::string &path)
{
    std::ifstream in(path);
    if (!in) {
        std::fprintf(stderr, "ccal-peer: cannot open %s\n", path.c_str());
        std::exit(2);
    }
    Table t;
    std::string line;
    bool header = false;
    while (std::getline(in, line)) {
        if (line.empty()) {
            continue;
        }
        if (line[0] == '#') {
            t.comments.push_back(line);
            continue;
        }
        if (!header) {
            header = true;
            continue;
        }
        std::vector<double> row;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) {
            row.push_back(std::strtod(cell.c_str(), nullptr));
        }
        t.rows.push_back(row);
    }
    return t;
}

// the three numbers after key= in the comment lines (the first that has it)
cv::Vec3d vec_after(const Table &t, const std::string &key)
{
    for (const std::string &c : t.comments) {
        const size_t at = c.find(key + "=");
        if (at != std::string::npos) {
            cv::Vec3d v;
            const char *p = c.c_str() + at + key.size() + 1;
            for (int k = 0; k < 3; k++) {
                char *end = nullptr;
                v[k] = std::strtod(p, &end);
                p = *end == ',' ? end + 1 : end;
            }
            return v;
        }
    }
    std::fprintf(stderr, "ccal-peer: no %s= in the data's comments\n", key.c_str());
    std::exit(2);
}

const cv::Matx33d K800(800, 0, 320, 0, 800, 240, 0, 0, 1);

// cv::solvePnPRefineLM from the true pose moved as ccal-bench moves it
int pose(const std::string &name, const std::string &path, int calls)
{
    const Table t = read_table(path);
    std::vector<cv::Point3d> X;
    std::vector<cv::Point2d> uv;
    for (const std::vector<double> &r : t.rows) {
        X.emplace_back(r[0], r[1], r[2]);
        uv.emplace_back(r[5], r[6]);
    }
    const cv::Vec3d r0 = vec_after(t, "rvec") + cv::Vec3d(0.02, -0.015, 0.01);
    const cv::Vec3d t0 = vec_after(t, "tvec") + cv::Vec3d(0.05, -0.05, 0.2);
    cv::Mat r, tv;
    for (int k = 0; k < calls; k++) {
        r = cv::Mat(r0, true);
        tv = cv::Mat(t0, true);
        cv::solvePnPRefineLM(X, uv, K800, cv::noArray(), r, tv,
                             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 200, 1e-14));
    }
    std::printf("RESULT %s 800 1 320 240 %.10g %.10g %.10g %.10g %.10g %.10g\n", name.c_str(), r.at<double>(0),
                r.at<double>(1), r.at<double>(2), tv.at<double>(0), tv.at<double>(1), tv.at<double>(2));
    return 0;
}

// cv::calibrateCamera on the views of a calibration file (float points,
// as the python peers passed them); flags 233: the file's intrinsic guess,
// no lens; 232: no guess, no lens
void calib_views(const Table &t, std::vector<std::vector<cv::Point3f>> &obj,
                 std::vector<std::vector<cv::Point2f>> &img)
{
    for (const std::vector<double> &r : t.rows) {
        const size_t v = (size_t)r[0];
        if (obj.size() <= v) {
            obj.resize(v + 1);
            img.resize(v + 1);
        }
        obj[v].emplace_back((float)r[1], (float)r[2], (float)r[3]);
        img[v].emplace_back((float)r[4], (float)r[5]);
    }
}

int calib(const std::string &path, int calls)
{
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    calib_views(read_table(path), obj, img);
    cv::Mat Ke, dist;
    std::vector<cv::Mat> rv, tv;
    for (int k = 0; k < calls; k++) {
        Ke = cv::Mat(cv::Matx33d(760, 0, 330, 0, 760, 232, 0, 0, 1), true);
        dist = cv::Mat::zeros(5, 1, CV_64F);
        cv::calibrateCamera(obj, img, cv::Size(640, 480), Ke, dist, rv, tv, 233);
    }
    const double fx = Ke.at<double>(0, 0);
    std::printf("RESULT calib %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g\n", fx,
                Ke.at<double>(1, 1) / fx, Ke.at<double>(0, 2), Ke.at<double>(1, 2), rv[0].at<double>(0),
                rv[0].at<double>(1), rv[0].at<double>(2), tv[0].at<double>(0), tv[0].at<double>(1),
                tv[0].at<double>(2));
    return 0;
}

int calib10(const std::string &path, int calls)
{
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    calib_views(read_table(path), obj, img);
    cv::Mat Ke, dist;
    std::vector<cv::Mat> rv, tv;
    double rms = 0;
    for (int k = 0; k < calls; k++) {
        Ke = cv::Mat();
        dist = cv::Mat();
        rms = cv::calibrateCamera(obj, img, cv::Size(640, 480), Ke, dist, rv, tv, 232);
    }
    std::printf("RESULT calib10 %.10g %.10g %.10g %.10g\nCHECK calib10 rms %.9f\n", Ke.at<double>(0, 0),
                Ke.at<double>(1, 1), Ke.at<double>(0, 2), Ke.at<double>(1, 2), rms);
    return 0;
}

// cv::findChessboardCorners (9 x 6, default flags) and cv::cornerSubPix
// (the 11 x 11 window) on opencv-doc's left01.jpg read as grey
int chessboard(const std::string &photo, int calls)
{
    const cv::Mat g = cv::imread(photo, cv::IMREAD_GRAYSCALE);
    if (g.empty()) {
        std::fprintf(stderr, "ccal-peer: cannot read %s (Debian's opencv-doc)\n", photo.c_str());
        return 2;
    }
    std::vector<cv::Point2f> c;
    for (int k = 0; k < calls; k++) {
        if (!cv::findChessboardCorners(g, cv::Size(9, 6), c)) {
            std::fprintf(stderr, "ccal-peer: no board in %s\n", photo.c_str());
            return 1;
        }
        cv::cornerSubPix(g, c, cv::Size(5, 5), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::MAX_ITER, 30, 0.001));
    }
    double mu = 0, mv = 0;
    for (const cv::Point2f &p : c) {
        mu += p.x;
        mv += p.y;
    }
    std::printf("RESULT cb %.6f %.6f\n", mu / (double)c.size(), mv / (double)c.size());
    return 0;
}

// cv::projectPoints of ccal-bench's 100 points with its Jacobian
int project(int calls)
{
    std::vector<cv::Point3d> X;
    for (int k = 0; k < 100; k++) {
        X.emplace_back(-0.45 + 0.1 * (k % 10), -0.45 + 0.1 * (k / 10), 0.05 * (k % 3));
    }
    const cv::Vec3d r(0.1, -0.2, 0.05), t(0, 0, 2);
    const std::vector<double> d = {-0.25, 0.08, 0.001, -0.0005, 0.0};
    std::vector<cv::Point2d> p;
    cv::Mat J;
    for (int k = 0; k < calls; k++) {
        cv::projectPoints(X, r, t, K800, d, p, J);
    }
    double sum = 0;
    for (const cv::Point2d &q : p) {
        sum += q.x + q.y;
    }
    std::printf("CHECK project %.9f %dx%d\n", sum, J.rows, J.cols);
    return 0;
}

// cv::solvePnP (EPnP) on pnp_100, and cv::solvePnPRansac on it with every
// point k with k % 10 < 3 moved by 40 + k px (as ccal-bench moves them)
int pnp(const std::string &path, bool ransac, int calls)
{
    const Table t = read_table(path);
    std::vector<cv::Point3d> X;
    std::vector<cv::Point2d> uv;
    for (size_t k = 0; k < t.rows.size(); k++) {
        const std::vector<double> &r = t.rows[k];
        X.emplace_back(r[0], r[1], r[2]);
        cv::Point2d q(r[5], r[6]);
        if (ransac && k % 10 < 3) {
            q += (40.0 + (double)k) * cv::Point2d(std::cos(2.4 * (double)k), std::sin(2.4 * (double)k));
        }
        uv.push_back(q);
    }
    cv::setRNGSeed(1);
    cv::Mat r, tv;
    std::vector<int> inl;
    bool ok = false;
    for (int k = 0; k < calls; k++) {
        if (ransac) {
            ok = cv::solvePnPRansac(X, uv, K800, cv::noArray(), r, tv, false, 1000,
                                    (float)(std::sqrt(-2 * std::log(1e-3)) * 0.5), 0.999, inl,
                                    cv::SOLVEPNP_ITERATIVE);
        } else {
            ok = cv::solvePnP(X, uv, K800, cv::noArray(), r, tv, false, cv::SOLVEPNP_EPNP);
        }
    }
    const double truth[6] = {0.15, -0.25, 0.1, 0.1, -0.2, 5.0};
    double err = 0;
    for (int k = 0; k < 6; k++) {
        const double e = k < 3 ? r.at<double>(k) : tv.at<double>(k - 3);
        err = std::fmax(err, std::fabs(e - truth[k]) / (k < 3 ? 1.0 : 5.0));
    }
    int wrong = -1;
    if (ransac) {
        std::vector<char> in(X.size(), 0);
        for (int i : inl) {
            in[(size_t)i] = 1;
        }
        wrong = 0;
        for (size_t k = 0; k < X.size(); k++) {
            wrong += (in[k] != 0) != (k % 10 >= 3);
        }
    }
    std::printf("CHECK %s %s %.3g %d\n", ransac ? "ransac" : "epnp", ok ? "True" : "False", err, wrong);
    return ok && err < 1e-2 ? 0 : 1;
}

// cv::triangulatePoints on triangulate_100 (P1 = K[I|0], P2 = K[R|t]), and
// the same after cv::correctMatches with the pair's fundamental matrix
int triangulate(const std::string &path, bool refined, int calls)
{
    const Table t = read_table(path);
    const cv::Vec3d r2 = vec_after(t, "rvec"), t2 = vec_after(t, "tvec");
    cv::Matx33d R2;
    cv::Rodrigues(r2, R2);
    const cv::Matx34d P1 = K800 * cv::Matx34d(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0);
    const cv::Matx34d P2 = K800 * cv::Matx34d(R2(0, 0), R2(0, 1), R2(0, 2), t2[0], R2(1, 0), R2(1, 1), R2(1, 2),
                                              t2[1], R2(2, 0), R2(2, 1), R2(2, 2), t2[2]);
    const cv::Matx33d tx(0, -t2[2], t2[1], t2[2], 0, -t2[0], -t2[1], t2[0], 0);
    const cv::Matx33d Ki = K800.inv();
    const cv::Matx33d F = Ki.t() * tx * R2 * Ki;
    cv::Mat x1(1, (int)t.rows.size(), CV_64FC2), x2(1, (int)t.rows.size(), CV_64FC2);
    for (size_t k = 0; k < t.rows.size(); k++) {
        x1.at<cv::Vec2d>(0, (int)k) = cv::Vec2d(t.rows[k][3], t.rows[k][4]);
        x2.at<cv::Vec2d>(0, (int)k) = cv::Vec2d(t.rows[k][5], t.rows[k][6]);
    }
    cv::Mat Xh;
    for (int k = 0; k < calls; k++) {
        if (refined) {
            cv::Mat c1, c2;
            cv::correctMatches(F, x1, x2, c1, c2);
            cv::triangulatePoints(P1, P2, c1, c2, Xh);
        } else {
            cv::triangulatePoints(P1, P2, x1, x2, Xh);
        }
    }
    double worst = 0, sum = 0;
    for (size_t k = 0; k < t.rows.size(); k++) {
        for (int i = 0; i < 3; i++) {
            const double x = Xh.at<double>(i, (int)k) / Xh.at<double>(3, (int)k);
            worst = std::fmax(worst, std::fabs(x - t.rows[k][(size_t)i]));
            sum += x;
        }
    }
    std::printf("CHECK %s %.6g %.9f\n", refined ? "tri-refined" : "tri-linear", worst, sum);
    return worst < 0.5 ? 0 : 1;
}

void usage(FILE *to)
{
    std::fprintf(to, "usage: ccal-peer [--data DIR] [--photo JPG] --case "
                     "pose6|pose|pose100|calib|calib10|cb|project|epnp|ransac|tri-linear|tri-refined "
                     "[--calls K]\n"
                     "OpenCV's side of ccal-bench's cases (see scripts/bench.sh): the same data (DIR,\n"
                     "default bench/data), the OpenCV call K times (default 1), a RESULT or CHECK line.\n"
                     "Exit 0, 1 when OpenCV's answer is wrong, 2 on bad usage or a missing file.\n");
}

} // namespace

int main(int argc, char **argv)
{
    std::string data = "bench/data", which, photo = "/usr/share/doc/opencv-doc/examples/data/left01.jpg";
    int calls = 1;
    for (int i = 1; i < argc; i++) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        }
        if (i + 1 >= argc) {
            usage(stderr);
            return 2;
        }
        if (a == "--data") {
            data = argv[++i];
        } else if (a == "--case") {
            which = argv[++i];
        } else if (a == "--photo") {
            photo = argv[++i];
        } else if (a == "--calls") {
            calls = std::atoi(argv[++i]);
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (calls < 1) {
        usage(stderr);
        return 2;
    }
    cv::setNumThreads(0);
    if (which == "pose6" || which == "pose" || which == "pose100") {
        const char *n = which == "pose6" ? "6" : which == "pose" ? "22" : "100";
        return pose(which == "pose" ? "pose22" : which, data + "/pnp_" + n + ".csv", calls);
    }
    if (which == "calib") {
        return calib(data + "/calib_twoplane_1view.csv", calls);
    }
    if (which == "calib10") {
        return calib10(data + "/calib_planar_10views.csv", calls);
    }
    if (which == "cb") {
        return chessboard(photo, calls);
    }
    if (which == "project") {
        return project(calls);
    }
    if (which == "epnp" || which == "ransac") {
        return pnp(data + "/pnp_100.csv", which == "ransac", calls);
    }
    if (which == "tri-linear" || which == "tri-refined") {
        return triangulate(data + "/triangulate_100.csv", which == "tri-refined", calls);
    }
    usage(stderr);
    return 2;
}
