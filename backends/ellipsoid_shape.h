#pragma once
// An exact ellipsoid for Bullet's GJK/EPA and its sparse signed-distance field: the kidney of
// both backends that use Bullet's collision detection (xpbd, bullet). Private to backends/.
#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>

namespace rb {

// The support point for direction d is S^2 d / |S d| (S = diag(semi-axes)). The usual trick, a
// unit btMultiSphereShape with non-uniform local scaling, returns S d instead: a point on the
// ellipsoid but not the farthest one along d, so its distances come out up to ~1.4 mm too large
// on this kidney's flanks and a flap rests inside them.
class EllipsoidShape final : public btConvexInternalShape {
 public:
  explicit EllipsoidShape(const btVector3& semi_axes) : a_(semi_axes) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(0);
  }
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& d) const override {
    const btVector3 sd = d * a_;
    const btScalar len = sd.length();
    if (len < SIMD_EPSILON) return btVector3(a_.x(), 0, 0);
    return sd * a_ / len;
  }
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* d, btVector3* out,
                                                         int n) const override {
    for (int i = 0; i < n; ++i) out[i] = localGetSupportingVertexWithoutMargin(d[i]);
  }
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override {
    const btVector3 a2 = a_ * a_;
    inertia = btVector3(a2.y() + a2.z(), a2.x() + a2.z(), a2.x() + a2.y()) * (mass / 5);
  }
  const char* getName() const override { return "Ellipsoid"; }

 private:
  btVector3 a_;  // semi-axes, m
};

}  // namespace rb
