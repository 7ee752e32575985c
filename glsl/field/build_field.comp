#version 460
// Builds the quadric field (paper Sec. 5) in four passes, chosen by a define:
//   QT_FIELD_PASS_INIT    one invocation per grid point: d = sdf(p_c), axis n = -grad sdf / |grad sdf|
//                         (central differences), stored as (d, n); the k accumulator is reset.
//   QT_FIELD_PASS_RAYS    invocations over (grid point, rays), rays fastest, each tracing
//                         QT_FIELD_RAYS_PER_INVOCATION rays: sphere-trace each ray from p_c (its first
//                         step is the stored |d|, evaluated by INIT at p_c); at a hit,
//                         solve for the k of the quadric through the hit (quadric_k_for_point) and
//                         take the minimum over the point's rays with an atomic min on an
//                         order-preserving integer encoding of the float. With QT_FIELD_SKIP_RAYS,
//                         rays that cannot lower the point's minimum are not traced, or not to the
//                         end: those of a point already left without a quadric, and those that the
//                         k bounds along a ray (quadric/quadric.glsl) rule out. The host first runs
//                         this pass on a pilot, every ray_stride-th direction (FieldRayChunk), so that
//                         the full pass starts from a min close to the final one, and then the
//                         full pass runs over a work list:
//   QT_FIELD_PASS_COMPACT (with QT_FIELD_SKIP_RAYS) after the pilot, lists the blocks of invocations of
//                         the chunk's layers that still have a ray to trace, and the indirect dispatch
//                         over them.
//   QT_FIELD_PASS_FINISH  one invocation per grid point: k = min - margin, stored as (d, (2 + k) n).
// Directions: a Fibonacci sphere of `res.w` points (uniform to within a few %), instead of the paper
// code's latitude-longitude grid, which crowds its poles; the host lists them along a curve over the
// sphere (render::field_ray_directions) in the texel buffer qt_field_rays.
// Rays that leave the box without a hit add no constraint (the box holds the whole solid). A ray that
// runs out of steps adds the lowest k that a hit further on could need (its first hit lies beyond its
// last point): ahead of the grid point (dot(v, n) > 0) quadric_k_floor_ahead, otherwise the k of its
// last point, which k never decreases from along such a ray. A hit (or last point) that no k in
// [-1, 1] keeps out of the empty side makes the grid point's quadric unusable (its stored distance is
// still used). Grid points none of whose rays hit get k = -1, the narrowest quadric.
#extension GL_GOOGLE_include_directive : require

#include "render_interface.h"
#include "scene_api.glsl"
#include "quadric/quadric.glsl"

layout(local_size_x = QT_FIELD_GROUP_SIZE, local_size_y = 1, local_size_z = 1) in;

layout(set = 0, binding = QT_FIELD_BINDING_IMAGE, rgba32f) uniform image3D field_image;
layout(set = 0, binding = QT_FIELD_BINDING_K_BITS, std430) buffer KBits { uint k_bits[]; };
layout(set = 0, binding = QT_FIELD_BINDING_PARAMS, std140) uniform FieldUniform { FieldParams field_params; };

#include "field/field.glsl"

#if defined(QT_FIELD_PASS_RAYS) || defined(QT_FIELD_PASS_COMPACT)
layout(push_constant) uniform RayChunk { FieldRayChunk chunk; };
layout(set = 0, binding = QT_FIELD_BINDING_WORK, std430) buffer FieldWork {
    FieldWorkHeader work;
    uint work_items[];
};
#endif
layout(set = 0, binding = QT_FIELD_BINDING_RAYS) uniform samplerBuffer qt_field_rays;

// Order-preserving map of floats to uints: a < b  <=>  ordered(a) < ordered(b).
uint ordered(float f) {
    uint u = floatBitsToUint(f);
    return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}
float unordered(uint u) {
    return uintBitsToFloat((u & 0x80000000u) != 0u ? (u & 0x7fffffffu) : ~u);
}

const float K_NO_HIT = 2.0;    // initial value: no ray hit
const float K_INVALID = -3.0;  // no usable quadric
const float K_VALID_MIN = -1.5;  // a min over the rays below this is K_INVALID's: no quadric

uint linear_index(uvec3 i) { return (i.z * field_params.res.y + i.y) * field_params.res.x + i.x; }

#if defined(QT_FIELD_PASS_RAYS) || defined(QT_FIELD_PASS_COMPACT)
// Invocations per grid point in the chunk: a whole number of blocks of QT_FIELD_RAY_INTERLEAVE.
const uint QT_FIELD_BLOCK_RAYS = QT_FIELD_RAY_INTERLEAVE * QT_FIELD_RAYS_PER_INVOCATION;
uint chunk_blocks() { return (chunk.ray_count + QT_FIELD_BLOCK_RAYS - 1u) / QT_FIELD_BLOCK_RAYS; }

// What the ray pass and the compaction share about ray `ray` of the chunk from grid point pc (axis n),
// given the point's min so far `known`: c = dot(v, n) (> 0: towards the nearest surface), the floor
// of every k the ray can add ahead, the distance it is traced to, and whether it is skipped
// (QT_FIELD_SKIP_RAYS: it cannot lower `known`). A lower `known` never traces a ray further, so a
// ray skipped for some min is skipped for every lower one.
struct FieldRay {
    vec3 v;
    float c, k_floor, t_exit;
    bool skipped;
};
FieldRay field_ray(uint ray, vec3 pc, vec3 n, float unit, float known) {
    FieldRay r;
    r.v = texelFetch(qt_field_rays, int(chunk.first_ray + ray * chunk.ray_stride)).xyz;
    r.c = dot(r.v, n);
    r.k_floor = quadric_k_floor_ahead(r.c);
    // Exit from the grid's box (pc is inside it).
    vec3 lo = field_params.lo.xyz, hi = lo + vec3(field_params.res.xyz) * field_params.lo.w;
    vec3 inv = 1.0 / r.v;
    vec3 t_far = max((lo - pc) * inv, (hi - pc) * inv);
    r.t_exit = min(min(t_far.x, t_far.y), t_far.z);
    r.skipped = false;
#ifdef QT_FIELD_SKIP_RAYS
    // Ahead: every k this ray can add is above k_floor.
    r.skipped = r.c > 0.0 && known <= r.k_floor;
    // Behind: beyond this distance every k the ray can add is at least the min so far, so it stops
    // there as if it left the box (+inf where no distance does: ahead, or a min of 0 or more).
    r.t_exit = min(r.t_exit, quadric_k_reach_behind(r.c, known) * unit);
#endif
    return r;
}
#endif

#if defined(QT_FIELD_PASS_INIT) || defined(QT_FIELD_PASS_FINISH)
uvec3 point_index() {
    uint id = gl_GlobalInvocationID.x;
    uvec3 r = field_params.res.xyz;
    return uvec3(id % r.x, (id / r.x) % r.y, id / (r.x * r.y));
}
#endif

void main() {
#if defined(QT_FIELD_PASS_INIT)
    uvec3 r = field_params.res.xyz;
    if (gl_GlobalInvocationID.x >= r.x * r.y * r.z) return;
    uvec3 i = point_index();
    vec3 p = field_point(i);
    float h = 1e-3 * field_params.lo.w;
    float d = sdf(p);
    vec3 g = vec3(sdf(p + vec3(h, 0, 0)) - sdf(p - vec3(h, 0, 0)), sdf(p + vec3(0, h, 0)) - sdf(p - vec3(0, h, 0)),
                  sdf(p + vec3(0, 0, h)) - sdf(p - vec3(0, 0, h)));
    float len = length(g);
    bool ok = len > 0.0 && !isinf(len) && !isnan(len);
    // Towards the surface: down the gradient outside the solid, up it inside.
    vec3 n = ok ? -sign(d == 0.0 ? 1.0 : d) * g / len : vec3(0.0);
    imageStore(field_image, ivec3(i), vec4(d, n));
    k_bits[linear_index(i)] = ordered(ok ? K_NO_HIT : K_INVALID);

#elif defined(QT_FIELD_PASS_RAYS)
    // Neighbouring invocations trace neighbouring directions (qt_field_rays lists them along a
    // curve over the sphere) from one grid point: their rays start in one place and stay close,
    // so they meet the same surfaces after similar numbers of steps and, with pruning, pass
    // through the same cells, and a SIMD group's lanes stay together (docs/tracers.md, "The field's
    // rays in SIMD groups"). Each invocation traces several rays, one after the other
    // (render_interface.h): lavapipe runs the code outside a shader's loops for every lane, even
    // one that has returned, so an invocation costs a fixed time on top of its rays.
    uint blocks = chunk_blocks();
    uint invocation;
    uvec3 i;
    if (chunk.compacted != 0u) {
        // The blocks of the work list (QT_FIELD_PASS_COMPACT), one per INTERLEAVE invocations.
        uint n = gl_GlobalInvocationID.x / QT_FIELD_RAY_INTERLEAVE;
        if (n >= work.items) return;
        uint item = work_items[n], point = item / blocks, layer = field_params.res.x * field_params.res.y;
        invocation = item % blocks * QT_FIELD_RAY_INTERLEAVE + gl_GlobalInvocationID.x % QT_FIELD_RAY_INTERLEAVE;
        i = uvec3(point % field_params.res.x, point % layer / field_params.res.x, chunk.first_z + point / layer);
    } else {
        uint per_point = blocks * QT_FIELD_RAY_INTERLEAVE;
        invocation = gl_GlobalInvocationID.x % per_point;
        i = uvec3(gl_GlobalInvocationID.x / per_point, gl_GlobalInvocationID.y, chunk.first_z + gl_GlobalInvocationID.z);
        if (i.x >= field_params.res.x) return;
    }
    vec4 texel = imageLoad(field_image, ivec3(i));
    vec3 n = texel.yzw;
    if (dot(n, n) < 0.25) return;  // no axis: already invalid
    float d = texel.x;
    vec3 pc = field_point(i);
    uint slot = linear_index(i);
    float unit = field_quadric_unit(d);
    float tol = field_params.build.x;
    uint max_steps = uint(field_params.build.y);

    uint first = invocation / QT_FIELD_RAY_INTERLEAVE * QT_FIELD_BLOCK_RAYS + invocation % QT_FIELD_RAY_INTERLEAVE;
    float k_min = K_NO_HIT;  // over this invocation's rays
    float known0 = K_NO_HIT;
#ifdef QT_FIELD_SKIP_RAYS
    // The point's min so far (the other invocations' rays, the pilot's among them), read once: an
    // atomic per ray cost lavapipe a quarter of model 8's pruned build (docs/tracers.md, "One read of
    // the point's min per invocation").
    known0 = unordered(atomicOr(k_bits[slot], 0u));
#endif
    for (uint j = 0u; j < QT_FIELD_RAYS_PER_INVOCATION; ++j) {
        uint ray = first + j * QT_FIELD_RAY_INTERLEAVE;
        if (ray >= chunk.ray_count) break;
        // Rays that cannot lower the point's min so far (this invocation's and, read before its first
        // ray, the others') cannot change its k, and are not traced or not to the end: the field is
        // the same, whatever order the rays run in (tested). lavapipe ends the loops for a SIMD group
        // whose lanes, rays of one point, all stop.
        float known = min(k_min, known0);
#ifdef QT_FIELD_SKIP_RAYS
        // A point that another ray has left without a quadric keeps none whatever this ray meets.
        if (known < K_VALID_MIN) break;
#endif
        FieldRay fr = field_ray(ray, pc, n, unit, known);
        if (fr.skipped) continue;
        vec3 v = fr.v;
        float c = fr.c, k_floor = fr.k_floor, t_exit = fr.t_exit;

        // Sphere tracing with |sdf|: finds the first boundary crossing from outside and from inside.
        // Its first step starts at pc, where the SDF is the grid point's stored distance d (the INIT
        // pass evaluated it there), so that step costs no evaluation. (The one loop with each step's
        // evaluation at the end of the step before it gives the same field but made builds 4-60 %
        // longer on lavapipe: paper models 5-8, pruned and unpruned, alternating runs.)
        float t = 0.0;
        bool hit = false, converged = false;
        uint s = 0u;
        if (max_steps > 0u) {
            float r = abs(d);
            if (r < tol) { hit = true; converged = true; }
            t = hit ? 0.0 : r;
            if (!hit && t > t_exit) converged = true;
            s = 1u;
        }
        for (; !converged && s < max_steps; ++s) {
            float r = abs(sdf(pc + t * v));
            if (r < tol) { hit = true; converged = true; break; }
            t += r;
            if (t > t_exit) { converged = true; break; }
        }
        float k = K_NO_HIT;  // a ray that leaves the box adds no constraint
        if (!converged && c > 0.0) {
            k = k_floor;  // out of steps ahead: its hit, further on, needs no k below k_floor
        } else if (hit || !converged) {
            // The hit, or the last point of a ray out of steps (c <= 0: its hit, further on, needs
            // no k below this point's).
            vec3 q = t * v / unit;
            float qy = dot(q, n);
            float qx = length(q - qy * n);  // the radial part directly: no cancellation near the axis
            k = quadric_k_for_point(qx, qy);
            // A hit that even the narrowest quadric cannot keep out of its empty side: no quadric here.
            if (quadric_in_empty_side(k, n, q)) k = K_INVALID;
        }
        k_min = min(k_min, k);
#ifdef QT_FIELD_SKIP_RAYS
        if (k_min < K_VALID_MIN) break;  // this invocation's other rays cannot change the point
#endif
    }
    if (k_min < K_NO_HIT) atomicMin(k_bits[slot], ordered(k_min));

#elif defined(QT_FIELD_PASS_COMPACT)
    // After a chunk's pilot: the work list of its full ray pass, the blocks of INTERLEAVE invocations
    // that have a ray the pass would trace. On lavapipe a SIMD group whose lanes have all stopped still
    // runs one trip of every loop of the pass, an SDF evaluation among them, so a group of rays that
    // the pilot's min rules out costs that trip; the list leaves those groups out (docs/tracers.md,
    // "The work list of the full pass"). One invocation per block: x = point x * blocks + block,
    // y = point y, z = its layer in the chunk's slab. A block is listed when one of its rays is not
    // skipped (field_ray) for the min after the pilot and does more than its free first step: a ray
    // from |d| >= tol whose first step ends beyond its exit leaves the min as it is. The ray pass
    // reads a min no higher than this one, so it skips every ray skipped here, and the field is the
    // same (tested).
    uint blocks = chunk_blocks();
    uint block = gl_GlobalInvocationID.x % blocks;
    uvec3 i = uvec3(gl_GlobalInvocationID.x / blocks, gl_GlobalInvocationID.y, chunk.first_z + gl_GlobalInvocationID.z);
    if (i.x >= field_params.res.x) return;
    vec4 texel = imageLoad(field_image, ivec3(i));
    vec3 n = texel.yzw;
    if (dot(n, n) < 0.25) return;  // no axis: the ray pass returns at once
    float known = unordered(k_bits[linear_index(i)]);
    if (known < K_VALID_MIN) return;  // no quadric: the ray pass stops at once
    float d = texel.x;
    vec3 pc = field_point(i);
    float unit = field_quadric_unit(d);
    bool free_first_step = field_params.build.y >= 1.0 && abs(d) >= field_params.build.x;
    bool live = false;
    uint end = min(chunk.ray_count, (block + 1u) * QT_FIELD_BLOCK_RAYS);
    for (uint ray = block * QT_FIELD_BLOCK_RAYS; ray < end && !live; ++ray) {
        FieldRay fr = field_ray(ray, pc, n, unit, known);
        live = !fr.skipped && !(free_first_step && abs(d) > fr.t_exit);
    }
    if (!live) return;
    uint at = atomicAdd(work.items, 1u);
    work_items[at] = ((gl_GlobalInvocationID.z * field_params.res.y + i.y) * field_params.res.x + i.x) * blocks + block;
    // A new work group of the ray pass for every GROUP_SIZE / INTERLEAVE items.
    if (at % (QT_FIELD_GROUP_SIZE / QT_FIELD_RAY_INTERLEAVE) == 0u) atomicAdd(work.groups_x, 1u);

#elif defined(QT_FIELD_PASS_FINISH)
    uvec3 r = field_params.res.xyz;
    if (gl_GlobalInvocationID.x >= r.x * r.y * r.z) return;
    uvec3 i = point_index();
    vec4 texel = imageLoad(field_image, ivec3(i));
    float k = unordered(k_bits[linear_index(i)]);
    bool valid = k > K_VALID_MIN;
    if (k > 1.5) k = -1.0;  // no ray hit anything: the narrowest quadric
    k = max(k - field_params.tuning.x, -1.0);
    imageStore(field_image, ivec3(i), field_encode(texel.x, k, texel.yzw, valid));
#else
#error "build_field.comp: define one of QT_FIELD_PASS_INIT, QT_FIELD_PASS_RAYS, QT_FIELD_PASS_COMPACT, QT_FIELD_PASS_FINISH"
#endif
}
