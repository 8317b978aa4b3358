#include "math/portal_math.h"

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrum {

glm::mat4 mirrorMatrix(const Plane& plane) {
    const glm::vec3 n = plane.normal;
    glm::mat4 m(1.0f);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            m[c][r] -= 2.0f * n[r] * n[c];
    m[3] = glm::vec4(-2.0f * plane.d * n, 1.0f);
    return m;
}

std::optional<glm::vec3> refractDirection(const glm::vec3& v, const glm::vec3& n, float eta) {
    const float cos1 = -glm::dot(n, v);
    const float k = 1.0f - eta * eta * (1.0f - cos1 * cos1);
    if (k < 0.0f)
        return std::nullopt;
    const float cos2 = std::sqrt(k);
    return glm::normalize(eta * v + (eta * cos1 - cos2) * n);
}

glm::mat3 rotationBetween(const glm::vec3& from, const glm::vec3& to) {
    const glm::vec3 axis = glm::cross(from, to);
    const float s = glm::length(axis);
    const float c = glm::dot(from, to);
    if (s < 1e-7f) {
        if (c > 0.0f)
            return glm::mat3(1.0f);
        // Opposite: a half turn about any perpendicular.
        glm::vec3 p = glm::cross(from, glm::vec3(1.0f, 0.0f, 0.0f));
        if (glm::length(p) < 1e-3f)
            p = glm::cross(from, glm::vec3(0.0f, 1.0f, 0.0f));
        return glm::mat3(glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::normalize(p)));
    }
    return glm::mat3(glm::rotate(glm::mat4(1.0f), std::atan2(s, c), axis / s));
}

std::optional<glm::mat4> refractionTransform(const glm::vec3& eye, const glm::vec3& p,
                                             const glm::vec3& n, float eta, float distanceScale) {
    const glm::vec3 vi = p - eye;
    const float h = glm::length(vi);
    if (h <= 0.0f)
        return glm::mat4(1.0f);
    const glm::vec3 v = vi / h;
    const std::optional<glm::vec3> vref = refractDirection(v, n, eta);
    if (!vref)
        return std::nullopt;
    // T(x) = O' + R (x - O): the camera turns by R and its eye lands on O'.
    const glm::mat3 r = rotationBetween(v, *vref);
    const glm::vec3 virtualEye = p - distanceScale * h * *vref;
    glm::mat4 t(r);
    t[3] = glm::vec4(virtualEye - r * eye, 1.0f);
    return t;
}

glm::mat4 apparentDepthMatrix(const Plane& plane, float factor) {
    // x' = x - (1 - factor) (n·x + d) n
    const glm::vec3 n = plane.normal;
    const float k = 1.0f - factor;
    glm::mat4 m(1.0f);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            m[c][r] -= k * n[r] * n[c];
    m[3] = glm::vec4(-k * plane.d * n, 1.0f);
    return m;
}

namespace {

// The path to x, with x taken as lying at least a hair behind the last plane.
RefractedPath solvePath(const WarpInterfaces& w, const glm::dvec3& eye, const glm::dvec3& x) {
    const glm::dvec3 n(w.normal);
    const glm::vec3 xF(x);
    RefractedPath path;
    const glm::dvec3 v = x - eye;
    if (w.count == 0) {
        path.warped = path.entry = xF;
        path.direction = glm::vec3(glm::normalize(v));
        path.length = glm::length(v);
        return path;
    }
    // The layers: heights along the normal and indices. A layer x lies in front of counts
    // its part down to x; the last one at least `tiny` (see the header).
    const int crossed = w.count;
    const glm::dvec3 horizontal = v - n * glm::dot(n, v);
    const double distance = glm::length(horizontal);
    double h[kMaxWarpInterfaces + 1], index[kMaxWarpInterfaces + 1];
    for (int i = 0; i <= crossed; ++i) {
        index[i] = w.indices[i];
        const double below = i == 0 ? 0.0 : -(glm::dot(n, x) + w.offsets[i - 1]);
        if (i == 0)
            h[i] = std::max(glm::dot(n, eye) + w.offsets[0], 0.0);
        else if (i < crossed)
            h[i] = std::clamp(below, 0.0, static_cast<double>(w.offsets[i]) - w.offsets[i - 1]);
        else
            h[i] = std::max(below, 1e-5 * (h[0] + distance) + 1e-9);
    }
    const glm::dvec3 u =
        distance > 0.0 ? horizontal / distance : glm::dvec3(0.0); // towards x's foot
    // q = tan θ in the layer m of least index among those with height: p = n_m q / √(1 + q²)
    // stays below every layer's index, so every tan θ_i is finite.
    int m = -1;
    for (int i = 0; i <= crossed; ++i)
        if (h[i] > 0.0 && (m < 0 || index[i] < index[m]))
            m = i;
    double tangent[kMaxWarpInterfaces + 1] = {};
    double q = 0.0;
    if (m >= 0 && distance > 0.0) {
        auto evaluate = [&](double qq, double& derivative) {
            const double root = std::sqrt(1.0 + qq * qq);
            const double p = index[m] * qq / root;
            const double dp = index[m] / (root * root * root);
            double sum = -distance;
            derivative = 0.0;
            for (int i = 0; i <= crossed; ++i) {
                const double k = std::max(index[i] * index[i] - p * p, 1e-300);
                tangent[i] = i == m ? qq : p / std::sqrt(k);
                sum += h[i] * tangent[i];
                derivative += h[i] * (i == m ? 1.0 : index[i] * index[i] / (k * std::sqrt(k)) * dp);
            }
            return sum;
        };
        double lo = 0.0, hi = distance / h[m]; // D(q) >= h_m q
        double derivative = 0.0;
        double f = evaluate(q, derivative);
        for (int iteration = 0; iteration < 60; ++iteration) {
            // Converged when the Newton step is below resolution (tested before the bracket:
            // a step too small to move q must not turn into a bisection).
            if (derivative > 0.0 && std::abs(f) <= 1e-14 * (1.0 + q) * derivative)
                break;
            if (f < 0.0)
                lo = q;
            else
                hi = q;
            double next = derivative > 0.0 ? q - f / derivative : 0.5 * (lo + hi);
            if (!(next > lo && next < hi))
                next = 0.5 * (lo + hi); // Newton left the bracket: bisect
            q = next;
            f = evaluate(q, derivative);
            if (hi - lo <= 1e-15 * (1.0 + hi))
                break;
        }
        double unused = 0.0;
        evaluate(q, unused);
        path.invariant = index[m] * q / std::sqrt(1.0 + q * q);
    }
    double length = 0.0;
    for (int i = 0; i <= crossed; ++i)
        length += h[i] * std::sqrt(1.0 + tangent[i] * tangent[i]);
    const glm::dvec3 first = (u * tangent[0] - n) / std::sqrt(1.0 + tangent[0] * tangent[0]);
    const glm::dvec3 last =
        (u * tangent[crossed] - n) / std::sqrt(1.0 + tangent[crossed] * tangent[crossed]);
    path.warped = glm::vec3(eye + length * first);
    path.entry = glm::vec3(eye + h[0] * (u * tangent[0] - n));
    path.direction = glm::vec3(last);
    path.crossed = crossed;
    path.length = length;
    return path;
}

} // namespace

bool traceChain(const WarpInterfaces& w, const glm::dvec3& eye, const glm::dvec3& p1,
                glm::dvec3& exit, glm::dvec3& direction, double& length,
                std::optional<double>* order) {
    glm::dvec3 d = glm::normalize(p1 - eye);
    glm::dvec3 p = p1;
    length = glm::distance(eye, p1);
    double least = std::numeric_limits<double>::infinity();
    const auto stop = [&](std::optional<double> reached) {
        if (order)
            *order = reached;
        return false;
    };
    for (int k = 0; k < w.count; ++k) {
        const glm::dvec3 n(w.planeNormal(k));
        const double cos1 = -glm::dot(n, d);
        if (!(cos1 > 1e-12))
            return stop(std::nullopt); // parallel to the plane, or leaving it: not crossing it
        if (k > 0) {
            const double t = (glm::dot(n, p) + w.offsets[k]) / cos1;
            least = std::min(least, t);
            if (t < 0.0)
                return stop(least); // already beyond this plane: it misses its half-space
            p += t * d;
            length += t;
        }
        if (w.reflects(k)) {
            d = glm::normalize(d + 2.0 * cos1 * n);
            continue;
        }
        const double eta = static_cast<double>(w.indices[k]) / w.indices[k + 1];
        const double s = 1.0 - eta * eta * (1.0 - cos1 * cos1);
        if (s < 0.0)
            return stop(std::nullopt); // total internal reflection
        d = glm::normalize(eta * d + (eta * cos1 - std::sqrt(s)) * n);
    }
    exit = p;
    direction = d;
    if (order)
        *order = least;
    return true;
}

std::optional<WarpInterfaces> unfoldedChain(const WarpInterfaces& w) {
    if (w.parallel || w.reflections == 0 || (w.reflections & (w.reflections - 1)) != 0 ||
        w.reflects(0))
        return std::nullopt;
    int mirrorPlane = 1;
    while (mirrorPlane < w.count && !w.reflects(mirrorPlane))
        ++mirrorPlane;
    if (mirrorPlane >= w.count)
        return std::nullopt;
    const glm::vec3 m = w.planeNormal(mirrorPlane);
    const float e = w.offsets[mirrorPlane];
    WarpInterfaces stack;
    stack.normal = w.normal;
    stack.indices[0] = w.indices[0];
    for (int k = 0; k < w.count; ++k) {
        if (k == mirrorPlane)
            continue;
        glm::vec3 n = w.planeNormal(k);
        float d = w.offsets[k];
        if (k > mirrorPlane) {
            // The plane mirrored: y lies on it where its mirror image lies on the plane.
            const float along = glm::dot(n, m);
            n -= 2.0f * along * m;
            d -= 2.0f * e * along;
        }
        // The first plane's normal to a microradian (a stack solved as parallel but traced
        // through planes a milliradian apart would miss its points by more than the chain's
        // tolerance), and beyond the plane before it.
        if (glm::dot(n, stack.normal) <= 0.0f || glm::length(glm::cross(n, stack.normal)) > 1e-6f ||
            (stack.count > 0 && d <= stack.offsets[stack.count - 1]))
            return std::nullopt;
        stack.offsets[stack.count] = d;
        stack.indices[++stack.count] = w.indices[k + 1];
    }
    return stack;
}

namespace {

// refractedPath's treatment of points in front of the last plane (see the header), around a
// solver of points behind it.
template <typename Solve>
RefractedPath continuedPath(const WarpInterfaces& w, const glm::dvec3& eye, const glm::dvec3& x,
                            Solve solve) {
    // The last plane's normal turned away from what it shows: a reflecting plane shows what
    // lies on its positive side.
    const double turn = w.reflects(w.count - 1) ? -1.0 : 1.0;
    const glm::dvec3 nLast = turn * glm::dvec3(w.planeNormal(w.count - 1)), n0(w.normal);
    const double front = glm::dot(nLast, x) + turn * w.offsets[w.count - 1];
    if (front <= 0.0)
        return solve(x);
    // In front of the last plane (a clipped vertex): the warp continued linearly from its foot
    // on the plane, by its rate of change with depth there, so that a segment crossing the
    // plane stays nearly straight under the warp and clipping it lands where it should. Where
    // that rate explodes (leaving a denser medium outside the Snell window's footprint, where
    // everything just beyond the plane is seen at the critical angle) the point is taken as
    // lying a hair behind the plane instead, which keeps the map continuous.
    const glm::dvec3 foot = x - nLast * front;
    const glm::dvec3 v = foot - eye;
    const double scale =
        1e-3 * (glm::dot(n0, eye) + w.offsets[0] + glm::length(v - n0 * glm::dot(n0, v))) + 1e-9;
    RefractedPath inner = solve(foot - nLast * scale);
    const glm::dvec3 slope = (foot - glm::dvec3(inner.warped)) / scale;
    if (glm::length(slope) > kMaxWarpSlope)
        return solve(x);
    inner.warped = glm::vec3(foot + front * slope);
    return inner;
}

} // namespace

RefractedPath chainPath(const WarpInterfaces& w, const glm::vec3& eyeF, const glm::vec3& xF) {
    const glm::dvec3 eye(eyeF), x(xF), n0(w.normal);
    // A point (`point`, else a direction) mirrored back across the chain's reflecting planes,
    // last first.
    const auto mirroredBack = [&](glm::dvec3 v, bool point) {
        for (int k = w.count - 1; k >= 1; --k)
            if (w.reflects(k)) {
                const glm::dvec3 n(w.planeNormal(k));
                v -= 2.0 * (glm::dot(n, v) + (point ? w.offsets[k] : 0.0)) * n;
            }
        return v;
    };
    // The path with its reflections unfolded ends at x mirrored back.
    const glm::dvec3 unfolded = mirroredBack(x, true);
    // The first-interface solution to x unfolded: the start, and the answer where there is no
    // path (near where a path would put x, so that the tessellation's levels and frustum test
    // stay meaningful where the chain has none).
    WarpInterfaces first = w;
    first.count = std::min(w.count, 1);
    first.parallel = true;
    first.reflections = 0;
    RefractedPath fallback = refractedPath(first, eyeF, glm::vec3(unfolded));
    if (w.count <= 1)
        return fallback;
    fallback.exact = false;
    const double h0 = glm::dot(n0, eye) + w.offsets[0];
    if (h0 <= 0.0)
        return fallback;
    const glm::dvec3 foot = eye - n0 * h0;
    const double scale = h0 + glm::length(x - eye);
    if (const std::optional<WarpInterfaces> stack = unfoldedChain(w)) {
        // The unfolded path ends behind the stack's last plane, or there is none.
        const double beyond = glm::dot(n0, unfolded) + stack->offsets[stack->count - 1];
        // x on the stack's last plane, to the tolerance, is solved a hair behind it, which on
        // the edge where the reflecting face meets that plane misses the chain's order:
        // Gauss-Newton decides there, as for other chains. Elsewhere there is no path where
        // the stack's has none.
        const bool onLastPlane = std::abs(beyond) <= kChainTolerance * scale;
        if (beyond <= kChainTolerance * scale) {
            RefractedPath straight = solvePath(*stack, eye, unfolded);
            glm::dvec3 exit, direction;
            double length = 0.0;
            std::optional<double> order;
            if (traceChain(w, eye, glm::dvec3(straight.entry), exit, direction, length, &order)) {
                // x's offset from the final ray; x on the last plane (a volume's edge on a
                // reflecting face) is the ray's start.
                const glm::dvec3 to = x - exit;
                const double ahead = std::max(glm::dot(to, direction), 0.0);
                if (glm::length(to - direction * ahead) <= kChainTolerance * scale) {
                    RefractedPath path = straight;
                    path.direction = glm::vec3(direction);
                    path.crossed = w.count;
                    path.invariant = 0.0;
                    path.exact = true;
                    path.margin = order;
                    return path;
                }
            } else if (!onLastPlane && order) {
                // The chain's order breaks: no path, and the stack's goes on smoothly past
                // where the chain's end, its final direction mirrored back as the chain's is.
                straight.direction = glm::vec3(mirroredBack(glm::dvec3(straight.direction), false));
                straight.exact = false;
                straight.margin = order;
                return straight;
            }
        }
        if (!onLastPlane)
            return fallback;
    }
    const glm::dvec3 axisU = glm::normalize(
        std::abs(n0.x) < 0.9 ? glm::cross(n0, glm::dvec3(1, 0, 0)) : glm::cross(n0, {0, 1, 0}));
    const glm::dvec3 axisV = glm::cross(n0, axisU);
    struct Trace {
        glm::dvec3 exit, direction, residual;
        double error = 0.0, length = 0.0;
    };
    auto trace = [&](const glm::dvec2& q, Trace& t) {
        if (!traceChain(w, eye, foot + q.x * axisU + q.y * axisV, t.exit, t.direction, t.length))
            return false;
        const glm::dvec3 to = x - t.exit;
        const double ahead = glm::dot(to, t.direction);
        if (ahead <= 0.0)
            return false; // x lies behind the final ray's start
        t.residual = to - t.direction * ahead;
        t.error = glm::length(t.residual);
        return true;
    };
    auto coordinates = [&](const glm::dvec3& p) {
        return glm::dvec2(glm::dot(p - foot, axisU), glm::dot(p - foot, axisV));
    };
    // The start: the first-interface solution to x unfolded (exact when the chain only
    // refracts at its first plane).
    glm::dvec2 q = coordinates(glm::dvec3(fallback.entry));
    Trace current;
    if (!trace(q, current) &&
        !(w.hasStart && trace(q = coordinates(glm::dvec3(w.start)), current))) {
        // The straight line from the eye to x, where it meets the first plane.
        const double along = glm::dot(n0, x - eye);
        if (along >= 0.0)
            return fallback;
        q = coordinates(eye + (x - eye) * (h0 / -along));
        if (!trace(q, current))
            return fallback;
    }
    for (int iteration = 0; iteration < 24 && current.error > 1e-13 * scale; ++iteration) {
        // Given up after 4 iterations still 1e-2 of the scale off: no path, as the shader.
        if (iteration >= 4 && current.error > 1e-2 * scale)
            break;
        const double h = 1e-7 * scale;
        glm::dvec3 column[2];
        bool jacobian = true;
        for (int j = 0; j < 2 && jacobian; ++j) {
            glm::dvec2 step(0.0);
            step[j] = h;
            Trace t;
            if (trace(q + step, t))
                column[j] = (t.residual - current.residual) / h;
            else if (trace(q - step, t))
                column[j] = (current.residual - t.residual) / h;
            else
                jacobian = false;
        }
        if (!jacobian)
            break;
        // Gauss-Newton: (JᵀJ) δ = -Jᵀ r.
        const double a11 = glm::dot(column[0], column[0]), a12 = glm::dot(column[0], column[1]),
                     a22 = glm::dot(column[1], column[1]);
        const double b1 = -glm::dot(column[0], current.residual),
                     b2 = -glm::dot(column[1], current.residual);
        const double det = a11 * a22 - a12 * a12;
        if (!(det > 1e-24 * a11 * a22))
            break;
        glm::dvec2 delta((b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det);
        bool accepted = false;
        for (int halving = 0; halving < 10 && !accepted; ++halving, delta *= 0.5) {
            Trace t;
            if (trace(q + delta, t) && t.error < current.error) {
                q += delta;
                current = t;
                accepted = true;
            }
        }
        if (!accepted)
            break;
    }
    if (current.error > kChainTolerance * scale)
        return fallback;
    RefractedPath path;
    const glm::dvec3 p1 = foot + q.x * axisU + q.y * axisV;
    const double length = current.length + glm::distance(current.exit, x);
    const glm::dvec3 firstDirection = glm::normalize(p1 - eye);
    path.warped = glm::vec3(eye + length * firstDirection);
    path.entry = glm::vec3(p1);
    path.direction = glm::vec3(current.direction);
    path.crossed = w.count;
    path.length = length;
    path.exact = true;
    return path;
}

RefractedPath refractedPath(const WarpInterfaces& w, const glm::vec3& eyeF, const glm::vec3& xF) {
    const glm::dvec3 eye(eyeF), x(xF);
    if (w.count == 0)
        return solvePath(w, eye, x);
    if (w.parallel)
        return continuedPath(w, eye, x, [&](const glm::dvec3& p) { return solvePath(w, eye, p); });
    return continuedPath(w, eye, x,
                         [&](const glm::dvec3& p) { return chainPath(w, eyeF, glm::vec3(p)); });
}

float vertexTessellationLevel(const WarpInterfaces& interfaces, const glm::vec3& eye,
                              const glm::mat4& viewProjection, const glm::vec2& finalImageSize,
                              const glm::vec3& a, const glm::vec3& b) {
    const RefractedPath ra = refractedPath(interfaces, eye, a);
    const RefractedPath rb = refractedPath(interfaces, eye, b);
    const RefractedPath rm = refractedPath(interfaces, eye, 0.5f * (a + b));
    const glm::vec4 ca = viewProjection * glm::vec4(ra.warped, 1.0f);
    const glm::vec4 cb = viewProjection * glm::vec4(rb.warped, 1.0f);
    const glm::vec4 cm = viewProjection * glm::vec4(rm.warped, 1.0f);
    const auto unplaced = [](const RefractedPath& r) { return !r.exact && !r.margin; };
    const bool boundary =
        (ra.exact || rb.exact || rm.exact) && (unplaced(ra) || unplaced(rb) || unplaced(rm));
    if (ca.w <= 1e-6f || cb.w <= 1e-6f || cm.w <= 1e-6f)
        return kMaxTessellationLevel; // an edge reaching behind the eye: as fine as allowed
    const glm::vec2 half = 0.5f * finalImageSize;
    const glm::vec2 pa = half * glm::vec2(ca) / ca.w, pb = half * glm::vec2(cb) / cb.w,
                    pm = half * glm::vec2(cm) / cm.w;
    const float length = glm::length(pa - pb);
    const float deviation = glm::length(pm - 0.5f * (pa + pb));
    const float segment =
        boundary ? kTessellationBoundarySegmentPixels : kTessellationSegmentPixels;
    const float segments =
        std::max(length / segment, std::sqrt(deviation / kTessellationDeviationPixels));
    return std::clamp(std::ceil(segments), 1.0f, kMaxTessellationLevel);
}

namespace {
// cos θ2 by Snell's law, or a negative value under total internal reflection.
float transmittedCosine(float cosIncident, float n1, float n2) {
    const float eta = n1 / n2;
    const float k = 1.0f - eta * eta * (1.0f - cosIncident * cosIncident);
    return k < 0.0f ? -1.0f : std::sqrt(k);
}
} // namespace

bool totalInternalReflection(float cosIncident, float n1, float n2) {
    return transmittedCosine(cosIncident, n1, n2) < 0.0f;
}

float schlickFresnel(float cosIncident, float n1, float n2) {
    const float cos2 = transmittedCosine(cosIncident, n1, n2);
    if (cos2 < 0.0f)
        return 1.0f;
    const float cosine = n1 <= n2 ? cosIncident : cos2;
    const float f0 = (n1 - n2) * (n1 - n2) / ((n1 + n2) * (n1 + n2));
    return f0 + (1.0f - f0) * std::pow(1.0f - std::clamp(cosine, 0.0f, 1.0f), 5.0f);
}

float exactFresnel(float cosIncident, float n1, float n2) {
    const float cos2 = transmittedCosine(cosIncident, n1, n2);
    if (cos2 < 0.0f)
        return 1.0f;
    const float rs = (n1 * cosIncident - n2 * cos2) / (n1 * cosIncident + n2 * cos2);
    const float rp = (n2 * cosIncident - n1 * cos2) / (n2 * cosIncident + n1 * cos2);
    return 0.5f * (rs * rs + rp * rp);
}

float fresnelReflectance(FresnelMode mode, float cosIncident, float n1, float n2) {
    switch (mode) {
    case FresnelMode::Schlick: return schlickFresnel(cosIncident, n1, n2);
    case FresnelMode::Exact: return exactFresnel(cosIncident, n1, n2);
    case FresnelMode::None: break;
    }
    return totalInternalReflection(cosIncident, n1, n2) ? 1.0f : 0.0f;
}

std::vector<glm::vec3> clipPolygon(const std::vector<glm::vec3>& polygon, const glm::vec4& plane) {
    std::vector<glm::vec3> out;
    const size_t n = polygon.size();
    for (size_t i = 0; i < n; ++i) {
        const glm::vec3& a = polygon[i];
        const glm::vec3& b = polygon[(i + 1) % n];
        const float da = glm::dot(glm::vec3(plane), a) + plane.w;
        const float db = glm::dot(glm::vec3(plane), b) + plane.w;
        if (da >= 0.0f)
            out.push_back(a);
        if ((da >= 0.0f) != (db >= 0.0f))
            out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

std::vector<glm::vec4> frustumPlanes(const glm::mat4& m) {
    const glm::mat4 t = glm::transpose(m); // rows of m as columns
    std::vector<glm::vec4> planes = {t[3] + t[0], t[3] - t[0], t[3] + t[1],
                                     t[3] - t[1], t[3] + t[2], t[3] - t[2]};
    for (glm::vec4& p : planes)
        p /= glm::length(glm::vec3(p));
    return planes;
}

float projectedArea(const std::vector<glm::vec3>& polygon, const glm::mat4& viewProjection,
                    int width, int height) {
    std::vector<glm::vec2> screen;
    for (const glm::vec3& p : polygon) {
        const glm::vec4 clip = viewProjection * glm::vec4(p, 1.0f);
        screen.emplace_back(0.5f * width * clip.x / clip.w, 0.5f * height * clip.y / clip.w);
    }
    float twiceArea = 0.0f;
    for (size_t i = 0; i < screen.size(); ++i) {
        const glm::vec2& a = screen[i];
        const glm::vec2& b = screen[(i + 1) % screen.size()];
        twiceArea += a.x * b.y - a.y * b.x;
    }
    return 0.5f * std::abs(twiceArea);
}

std::vector<glm::vec3> hullEdgesInImage(const std::vector<glm::vec3>& points,
                                        const glm::mat4& toClip, glm::vec2 texels, int maxEdges) {
    if (points.size() < 3)
        return {};
    std::vector<glm::dvec2> t;
    for (const glm::vec3& p : points) {
        const glm::dvec4 clip = glm::dmat4(toClip) * glm::dvec4(glm::dvec3(p), 1.0);
        if (!(clip.w > 0.0))
            return {};
        t.push_back((0.5 * glm::dvec2(clip) / clip.w + 0.5) * glm::dvec2(texels));
        // A point near the eye's plane lands far off: edges through it, in float, would lose
        // the texel the shader measures.
        if (!(glm::length(t.back()) < 1e5))
            return {};
    }
    // Andrew's monotone chain: the lower hull left to right, then the upper one back, each
    // turning counter-clockwise (so an edge's inside is on its left).
    std::sort(t.begin(), t.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
        return a.x < b.x || (a.x == b.x && a.y < b.y);
    });
    const auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    std::vector<glm::dvec2> hull;
    for (int pass = 0; pass < 2; ++pass) {
        const size_t start = hull.size();
        for (size_t k = 0; k < t.size(); ++k) {
            const glm::dvec2& p = pass == 0 ? t[k] : t[t.size() - 1 - k];
            while (hull.size() >= start + 2 && cross(hull[hull.size() - 2], hull.back(), p) <= 0.0)
                hull.pop_back();
            hull.push_back(p);
        }
        hull.pop_back(); // each chain's last point starts the other
    }
    if (hull.size() < 3 || hull.size() > static_cast<size_t>(maxEdges))
        return {};
    std::vector<glm::vec3> edges;
    for (size_t i = 0; i < hull.size(); ++i) {
        const glm::dvec2 along = hull[(i + 1) % hull.size()] - hull[i];
        const double length = glm::length(along);
        if (!(length > 1e-9))
            return {};
        const glm::dvec2 inward = glm::dvec2(-along.y, along.x) / length;
        edges.emplace_back(glm::vec2(inward), static_cast<float>(-glm::dot(inward, hull[i])));
    }
    return edges;
}

} // namespace vitrum
