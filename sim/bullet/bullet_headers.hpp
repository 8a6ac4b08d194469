#pragma once
// Bullet's headers, double precision (the pkg-config module defines BT_USE_DOUBLE_PRECISION),
// with the warnings our targets turn on silenced for them only. Include this, never a Bullet
// header directly; it is reachable from sim/bullet/ and the benchmarks only.

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <btBulletDynamicsCommon.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#pragma GCC diagnostic pop
