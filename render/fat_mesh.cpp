// The fat surface as a closed, shaded triangle mesh (top, bottom and rim) for the renderer.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <utility>

#include "retractbench/common/error.h"
#include "retractbench/render/renderer.h"

namespace rb {

FatMesh BuildFatMesh(const FatSurface& fat, double thickness) {
  FatMesh mesh;
  const int n = static_cast<int>(fat.nodes.size());
  for (const auto& t : fat.triangles) {
    for (int k : t) {
      if (k < 0 || k >= n) throw Error("BuildFatMesh: triangle index out of range");
    }
  }
  // Area-weighted vertex normals: smooth shading of the sheet, and the offset direction of the
  // shell's two faces.
  std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
  for (const auto& t : fat.triangles) {
    const Eigen::Vector3d f =
        (fat.nodes[t[1]] - fat.nodes[t[0]]).cross(fat.nodes[t[2]] - fat.nodes[t[0]]);
    for (int k : t) normal[k] += f;
  }
  for (auto& v : normal) {
    const double len = v.norm();
    v = len > 0 ? Eigen::Vector3d(v / len) : Eigen::Vector3d::UnitZ();
  }
  auto add = [&mesh](const Eigen::Vector3d& p, const Eigen::Vector3d& nrm) {
    mesh.vertices.push_back(p.cast<float>());
    mesh.normals.push_back(nrm.cast<float>());
  };
  if (thickness <= 0) {
    for (const auto& t : fat.triangles) {
      for (int k : t) add(fat.nodes[k], normal[k]);
    }
    return mesh;
  }
  const double h = 0.5 * thickness;
  for (const auto& t : fat.triangles) {
    for (int k : t) add(fat.nodes[k] + h * normal[k], normal[k]);
    for (int j = 2; j >= 0; --j) add(fat.nodes[t[j]] - h * normal[t[j]], -normal[t[j]]);
  }
  // Rim: a quad between the two faces along every boundary edge (an edge of one triangle only).
  std::map<std::pair<int, int>, int> edge_count;
  for (const auto& t : fat.triangles) {
    for (int j = 0; j < 3; ++j) {
      const int a = t[j], b = t[(j + 1) % 3];
      ++edge_count[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& t : fat.triangles) {
    for (int j = 0; j < 3; ++j) {
      const int a = t[j], b = t[(j + 1) % 3];
      if (edge_count[{std::min(a, b), std::max(a, b)}] != 1) continue;
      const Eigen::Vector3d at = fat.nodes[a] + h * normal[a], ab = fat.nodes[a] - h * normal[a];
      const Eigen::Vector3d bt = fat.nodes[b] + h * normal[b], bb = fat.nodes[b] - h * normal[b];
      Eigen::Vector3d out = (fat.nodes[b] - fat.nodes[a]).cross(normal[a] + normal[b]);
      out = out.norm() > 0 ? Eigen::Vector3d(out.normalized()) : normal[a];
      add(at, out), add(ab, out), add(bb, out);
      add(at, out), add(bb, out), add(bt, out);
    }
  }
  return mesh;
}

}  // namespace rb
