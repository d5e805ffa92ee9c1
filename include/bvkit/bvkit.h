// bvkit: fast, tight, guaranteed bounding volumes of 3D point sets.
// Implements Karlsson, Winberg, Larsson, "Parallel Construction of Bounding
// Volumes" (SIGRAD 2010), and goes past it. Start at compute.h.
#pragma once

#include "bvkit/aabb.h"
#include "bvkit/batch.h"
#include "bvkit/bvh.h"
#include "bvkit/collide.h"
#include "bvkit/compute.h"
#include "bvkit/errors.h"
#include "bvkit/kdop.h"
#include "bvkit/normal_sets.h"
#include "bvkit/obb.h"
#include "bvkit/partial.h"
#include "bvkit/points.h"
#include "bvkit/polytope.h"
#include "bvkit/sphere.h"
#include "bvkit/targets.h"
#include "bvkit/vec3.h"
#include "bvkit/version.h"
