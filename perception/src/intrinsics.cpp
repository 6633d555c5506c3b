// Intrinsics stage: camera intrinsics from an organized cloud (u = fx x/z + cx). They tell
// whether S is an optical camera frame, and which way is "image up" (a camera looks down on its
// table).
#include <algorithm>
#include <cmath>

#include "pipeline.h"

namespace octoclear::perception::detail {

Intrinsics estimateIntrinsics(const Preprocessed& pre) {
  Intrinsics out;
  if (!pre.organized) return out;
  const auto& P = pre.P;
  const auto& valid = pre.valid;
  const auto width = static_cast<std::size_t>(pre.width);
  double sxx = 0, sx = 0, su = 0, sxu = 0, n = 0, syy = 0, sy = 0, sv = 0, syv = 0;
  const std::size_t step = std::max<std::size_t>(1, valid.size() / 5000);
  for (std::size_t k = 0; k < valid.size(); k += step) {
    const int i = valid[k];
    const Vec3& p = P[i];
    if (std::abs(p.z()) < 1e-3) continue;
    const double a = p.x() / p.z(), b = p.y() / p.z();
    const double u = static_cast<double>(i % width), v = static_cast<double>(i / width);
    sxx += a * a; sx += a; su += u; sxu += a * u;
    syy += b * b; sy += b; sv += v; syv += b * v;
    n += 1;
  }
  const double fx = (n * sxu - sx * su) / (n * sxx - sx * sx);
  const double cx = (su - fx * sx) / n;
  const double fy = (n * syv - sy * sv) / (n * syy - sy * sy);
  const double cy = (sv - fy * sy) / n;
  double err = 0;
  int m = 0;
  for (std::size_t k = 0; k < valid.size(); k += step) {
    const int i = valid[k];
    const Vec3& p = P[i];
    if (std::abs(p.z()) < 1e-3) continue;
    const double u = static_cast<double>(i % width), v = static_cast<double>(i / width);
    err += std::abs(fx * p.x() / p.z() + cx - u) + std::abs(fy * p.y() / p.z() + cy - v);
    ++m;
  }
  err /= std::max(1, m);
  if (!(std::isfinite(err) && err < 2.0 && std::isfinite(fx) && std::isfinite(fy))) return out;
  out.camera_frame = true;
  out.fx_signed = fx;
  out.fy_signed = fy;
  out.camera.width_px = pre.width;
  out.camera.height_px = pre.height;
  out.camera.fx = std::abs(fx);
  out.camera.fy = std::abs(fy);
  out.camera.cx = cx;
  out.camera.cy = cy;
  double zs = 0;
  for (std::size_t k = 0; k < valid.size(); k += step) zs += P[valid[k]].z();
  const double zsign = zs >= 0 ? 1.0 : -1.0;
  // Rows grow with fy*y/z; image up is the direction of decreasing rows.
  out.image_up_S = Vec3(0, -(fy >= 0 ? 1.0 : -1.0) * zsign, 0);
  return out;
}

}  // namespace octoclear::perception::detail
