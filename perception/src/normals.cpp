// Normals stage: PCA normals of the object candidates (in S, towards the sensor) and their
// curvature, from an image window when the cloud is organized, from k nearest neighbours
// otherwise.
#include <Eigen/Eigenvalues>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "pipeline.h"

namespace octoclear::perception::detail {
namespace {

// The PCA normal of P[nb] at p, towards the sensor; `curvature` gets its PCA curvature (kept
// as it is for fewer than 3 neighbours).
Vec3 pcaNormal(const std::vector<Vec3>& P, const std::vector<int>& nb, const Vec3& p, const Vec3& origin_S,
               float& curvature) {
  if (nb.size() < 3) return Vec3::Zero();
  Vec3 c = Vec3::Zero();
  for (int j : nb) c += P[j];
  c /= static_cast<double>(nb.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int j : nb) C += (P[j] - c) * (P[j] - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);  // closed form for 3x3: several times faster than the iterative solver
  Vec3 n = es.eigenvectors().col(0);
  if (n.dot(origin_S - p) < 0) n = -n;
  const double tr = es.eigenvalues().sum();
  curvature = tr > 0 ? static_cast<float>(es.eigenvalues()(0) / tr) : 1.0f;
  return n;
}

void organizedNormals(const Preprocessed& pre, const SupportPoints& sp, const PerceptionConfig& cfg, Normals& out) {
  const auto& P = pre.P;
  const int w = pre.width, h = pre.height;
  const int r = cfg.normal_window_px;
  std::vector<int> nb;
  for (std::size_t k = 0; k < sp.cand.size(); ++k) {
    const int i = sp.cand[k];
    const int u = i % w, v = i / w;
    const Vec3& p = P[i];
    const double thr = 3.0 * (cfg.neighbour_distance_m + cfg.neighbour_distance_per_m2 * p.squaredNorm()) * r;
    nb.clear();
    const int step = r >= 3 ? 2 : 1;  // every other pixel of wide windows: same plane, 1/4 of the work
    for (int dv = -r; dv <= r; dv += step) {
      const int vv = v + dv;
      if (vv < 0 || vv >= h) continue;
      for (int du = -r; du <= r; du += step) {
        const int uu = u + du;
        if (uu < 0 || uu >= w) continue;
        const int j = vv * w + uu;
        if (sp.cand_of[j] < 0) continue;
        if ((P[j] - p).squaredNorm() > thr * thr) continue;
        nb.push_back(j);
      }
    }
    out.n[k] = pcaNormal(P, nb, p, pre.origin_S, out.curvature[k]);
  }
}

void knnNormals(const Preprocessed& pre, const SupportPoints& sp, const PerceptionConfig& cfg, Normals& out) {
  const auto& P = pre.P;
  const std::size_t nc = sp.cand.size();
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const Vec3& p = P[sp.cand[k]];
    (*pc)[k] = pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(pc);
  out.knn.resize(nc);
  std::vector<int> nn;
  std::vector<float> d2;
  std::vector<int> nb;
  for (std::size_t k = 0; k < nc; ++k) {
    tree.nearestKSearch((*pc)[k], cfg.normal_knn, nn, d2);
    nb.clear();
    for (int j : nn) nb.push_back(sp.cand[j]);
    out.n[k] = pcaNormal(P, nb, P[sp.cand[k]], pre.origin_S, out.curvature[k]);
    out.knn[k] = nn;
  }
}

}  // namespace

Normals estimateNormals(const Preprocessed& pre, const SupportPoints& sp, const PerceptionConfig& cfg) {
  Normals out;
  out.n.assign(sp.cand.size(), Vec3::Zero());
  out.curvature.assign(sp.cand.size(), 1.0f);
  if (pre.organized) {
    organizedNormals(pre, sp, cfg, out);
  } else if (!sp.cand.empty()) {
    knnNormals(pre, sp, cfg, out);
  }
  return out;
}

}  // namespace octoclear::perception::detail
