// The fragment stage of every program: the layers of SCENES.md "Surfaces" (base colour, lit
// lighting, mirror and glass with the portal images) that a material's layer expression
// combines, with the variant defines of render/programs.cpp.
struct Light {
    vec4 positionType;   // w: LIGHT_DIRECTIONAL, LIGHT_POINT or LIGHT_SPOT
    vec4 directionRange; // w: range, 0 for none
    vec4 colorIntensity;
    vec4 cone;           // cos(outer), cos(inner)
};
// Listed lights (LIGHT_SUM) are read from a uniform block, which llvmpipe loads once for all
// pixels; the loop over many reads a storage buffer. The same buffer, std140 = std430 here.
#ifdef LIGHT_SUM
layout(std140, binding = LIGHTS_BINDING) uniform Lights { Light lights[LIGHT_COUNT]; };
#else
layout(std430, binding = LIGHTS_BINDING) readonly buffer Lights { Light lights[]; };
#endif
// The paper's grid mapping: for the reflection (0) and refraction (1) image, the grid's
// rectangle in the portal's plane and (N + 1)² texture coordinates at its corners.
struct GridFrame {
    vec4 origin;
    vec4 u;
    vec4 v;
};
layout(std430, binding = GRID_BINDING) readonly buffer Grid {
    GridFrame gridFrames[2];
    vec2 gridCoords[];
};

// The program is made for one shading (SHADING: one of the SHADING_ constants), with or
// without a base colour texture (TEXTURED), world points (WRITE_POINTS) and the grid mapping
// (GRID_MAPPING): llvmpipe runs every branch of a shader for every pixel, masked, so work a
// material does not need is compiled out, not skipped at run time.
layout(location = BASE_COLOR_FACTOR_LOCATION) uniform vec4 baseColorFactor;
layout(location = AMBIENT_LOCATION) uniform vec3 ambient;
layout(location = LIGHT_COUNT_LOCATION) uniform int lightCount;
layout(location = DOUBLE_SIDED_LOCATION) uniform bool doubleSided;
// World space to the reflection view's clip space; the same for the refraction view.
layout(location = REFLECTION_MATRIX_LOCATION) uniform mat4 reflectionMatrix;
layout(location = REFRACTION_MATRIX_LOCATION) uniform mat4 refractionMatrix;
layout(location = HAS_REFLECTION_LOCATION) uniform bool hasReflection;
layout(location = HAS_REFRACTION_LOCATION) uniform bool hasRefraction;
// The portal's normal, towards the eye.
layout(location = FACING_NORMAL_LOCATION) uniform vec3 facingNormal;
layout(location = N_NEAR_LOCATION) uniform float nNear;
layout(location = N_FAR_LOCATION) uniform float nFar;
layout(location = TRANSMISSION_LOCATION) uniform float transmission;
layout(location = FRESNEL_MODE_LOCATION) uniform int fresnelMode; // FRESNEL_SCHLICK, ...
// The view's (virtual) eye, world space.
layout(location = EYE_POSITION_LOCATION) uniform vec3 eyePosition;
layout(location = GRID_SIZE_LOCATION) uniform int gridSize; // N of the grid mapping
// Bit 0 (reflection), bit 1 (refraction): the child sees from this view's eye through a warp
// (vertex mode), so its image is sampled where this point is drawn, not where it is.
layout(location = WARPED_LOOKUP_LOCATION) uniform int warpedLookup;
// A warped view inside a (convex) volume draws only what lies inside it: what lies beyond its
// faces is seen through them, in their children. Without this the warp's chords would let
// surfaces a millimetre outside a face (a pool's tiles) poke through it. Planes outwards,
// moved out by the clip offset. Only in the warp program (WARPED_VIEW), so that the forward
// program keeps no discard.
#ifdef WARPED_VIEW
layout(location = VOLUME_PLANE_COUNT_LOCATION) uniform int volumePlaneCount;
layout(location = VOLUME_PLANES_LOCATION) uniform vec4 volumePlanes[MAX_VOLUME_PLANES];
#endif
layout(binding = BASE_COLOR_TEXTURE_UNIT) uniform sampler2D baseColorTexture;
layout(binding = REFLECTION_IMAGE_UNIT) uniform sampler2D reflectionImage;
layout(binding = REFRACTION_IMAGE_UNIT) uniform sampler2D refractionImage;
layout(binding = REFLECTION_POINTS_UNIT) uniform sampler2D reflectionPoints;
layout(binding = REFRACTION_POINTS_UNIT) uniform sampler2D refractionPoints;
// The portal images with their mip chains, sampled trilinearly (blur()).
layout(binding = REFLECTION_BLUR_UNIT) uniform sampler2D reflectionBlur;
layout(binding = REFRACTION_BLUR_UNIT) uniform sampler2D refractionBlur;
// The glTF textures the pass's texture(i) layers sample (LAYER_TEXTURE_COUNT of them), and
// the frame's time in seconds, by which they scroll.
#if LAYER_TEXTURE_COUNT > 0
layout(binding = LAYER_TEXTURES_UNIT) uniform sampler2D layerTextures[LAYER_TEXTURE_COUNT];
#endif
layout(location = LAYER_TIME_LOCATION) uniform float layerTime;
in vec3 worldPosition;
in vec3 worldNormal;
in vec2 texCoord;
in vec4 vertexColor;
in vec3 warpedPosition;
in vec3 incidentDirection;
layout(location = FRAG_COLOR_OUTPUT) out vec4 fragColor;
#if WRITE_POINTS
// With RenderSettings::writePoints: xyz the world point the pixel's primary path ends on; w
// the flags kHasPoint (1) and kThroughPortal (2).
layout(location = FRAG_POINT_OUTPUT) out vec4 fragPoint;
#endif

// One light's irradiance at this point on the normal n; `type` LIGHT_DIRECTIONAL, LIGHT_POINT
// or LIGHT_SPOT.
vec3 lightIrradiance(Light light, int type, vec3 n) {
    vec3 toLight;
    vec3 e = light.colorIntensity.rgb * light.colorIntensity.w;
    if (type == LIGHT_DIRECTIONAL) {
        toLight = -light.directionRange.xyz;
    } else {
        vec3 d = light.positionType.xyz - worldPosition;
        float distance = length(d);
        float range = light.directionRange.w;
        if (range > 0.0 && distance > range)
            return vec3(0.0);
        toLight = d / distance;
        e /= distance * distance;
        if (type == LIGHT_SPOT) {
            // KHR_lights_punctual's cone falloff between the outer and inner angles.
            float cd = dot(light.directionRange.xyz, -toLight);
            float t = clamp((cd - light.cone.x) / max(light.cone.y - light.cone.x, 1e-4),
                            0.0, 1.0);
            e *= t * t;
        }
    }
    return max(dot(n, toLight), 0.0) * e;
}

// The scene's lights, each with its type known when compiling (LIGHT_SUM, made by the
// renderer: "sum += lightIrradiance(lights[0], 1, n);" a light), so that every pixel runs only
// its lights' own formulas; more than kMaxListedLights: a loop over them all.
vec3 irradiance(vec3 n) {
    vec3 sum = vec3(0.0);
#ifdef LIGHT_SUM
    LIGHT_SUM
#else
    for (int i = 0; i < lightCount; ++i)
        sum += lightIrradiance(lights[i], int(lights[i].positionType.w), n);
#endif
    return sum;
}

// Where this fragment's point lands in a portal image: exactly (projective) or by the paper's
// linear interpolation of texture coordinates over an N × N grid.
vec2 portalCoord(mat4 toClip, int gridSet) {
#if !GRID_MAPPING
    vec3 x = ((warpedLookup >> gridSet) & 1) != 0 ? warpedPosition : worldPosition;
    vec4 clip = toClip * vec4(x, 1.0);
    return 0.5 * clip.xy / clip.w + 0.5;
#else
    vec3 d = worldPosition - gridFrames[gridSet].origin.xyz;
    vec3 u = gridFrames[gridSet].u.xyz;
    vec3 v = gridFrames[gridSet].v.xyz;
    vec2 ab = clamp(vec2(dot(d, u) / dot(u, u), dot(d, v) / dot(v, v)), 0.0, 1.0) *
              float(gridSize);
    ivec2 cell = min(ivec2(ab), ivec2(gridSize - 1));
    vec2 f = ab - vec2(cell);
    int row = gridSize + 1;
    int base = gridSet * row * row + cell.y * row + cell.x;
    vec2 c00 = gridCoords[base], c10 = gridCoords[base + 1];
    vec2 c01 = gridCoords[base + row], c11 = gridCoords[base + row + 1];
    // Each cell is two triangles, (00, 10, 11) and (00, 11, 01), interpolated linearly.
    if (f.x >= f.y)
        return c00 + f.x * (c10 - c00) + f.y * (c11 - c10);
    return c00 + f.y * (c01 - c00) + f.x * (c11 - c01);
#endif
}

// Where each layer's image lies in its texture, as (origin, size) in texture coordinates: all
// of it, or its rectangle in an atlas, where one level of the view tree keeps its images side
// by side (src/plan/atlas.h).
layout(location = REFLECTION_RECT_LOCATION) uniform vec4 reflectionRect;
layout(location = REFRACTION_RECT_LOCATION) uniform vec4 refractionRect;

// A lookup at `uv` of a layer's image (0 to 1 over it) in its rectangle of `image`, clamped to
// the rectangle's outer texel centres: bilinear filtering then reads what an image of its own
// clamped to its edge would, never a neighbour in the atlas.
vec2 inImage(sampler2D image, vec4 rect, vec2 uv) {
    vec2 halfTexel = 0.5 / (vec2(textureSize(image, 0)) * rect.zw);
    return rect.xy + rect.zw * clamp(uv, halfTexel, 1.0 - halfTexel);
}

// The portal's outline in each image it shows (hullEdgesInImage() of
// src/math/portal_math.h): set 0 its reflection's, 1 its refraction's, 2 and 3 those of the
// images they fade from (FADE). Edge i of set k is portalEdges[k * MAX_PORTAL_EDGES + i], (n,
// c) with n·t + c how far inside that edge the image's point t (0 to its size in texels) lies,
// in texels; portalEdgeCounts[k] of them, 0 where lookups are not kept inside (portalEdgesInImages
// in src/render/renderer.cpp says where they are).
layout(location = PORTAL_EDGES_LOCATION) uniform vec3 portalEdges[PORTAL_EDGE_SETS * MAX_PORTAL_EDGES];
layout(location = PORTAL_EDGE_COUNTS_LOCATION) uniform ivec4 portalEdgeCounts;

// `uv` (0 to 1 over a layer's image) moved inside the portal's outline there until the four
// texels it is filtered from have their centres inside (|n.x| + |n.y| texels from each edge):
// a pixel at the portal's edge then shows only what the portal shows, not the texels beside it,
// which show what lies beyond the portal's plane outside it (for a face of a glass volume seen
// from inside, the background: dotted lines along the volume's edges). Once over the edges: at
// an acute corner the push off one edge can move it back across the one before, by a fraction
// of a texel. A second pass mends that, but it cost the glass cube's view 14 % of its frame on
// llvmpipe against 4 % for one (BENCHMARKS.md) and left the count of
// Reference.APortalsEdgePixelsShowWhatThePortalShowsNotWhatLiesBesideIt as it was.
vec2 insidePortal(sampler2D image, vec4 rect, vec2 uv, int edgeSet) {
    vec2 texels = vec2(textureSize(image, 0)) * rect.zw;
    vec2 t = uv * texels;
    for (int i = 0; i < portalEdgeCounts[edgeSet]; ++i) {
        vec3 edge = portalEdges[edgeSet * MAX_PORTAL_EDGES + i];
        float margin = abs(edge.x) + abs(edge.y);
        t += max(margin - (dot(edge.xy, t) + edge.z), 0.0) * edge.xy;
    }
    return t / texels;
}

// FADE: a layer whose image changed source (a kept image giving way to a fresh one) mixes in
// the one it showed before, by weights that fall from 1 to 0 over the fade's time.
layout(location = PREVIOUS_REFLECTION_MATRIX_LOCATION) uniform mat4 previousReflectionMatrix;
layout(location = PREVIOUS_REFRACTION_MATRIX_LOCATION) uniform mat4 previousRefractionMatrix;
layout(location = PREVIOUS_WEIGHTS_LOCATION) uniform vec2 previousWeights; // reflection, refraction
layout(binding = PREVIOUS_REFLECTION_UNIT) uniform sampler2D previousReflection;
layout(binding = PREVIOUS_REFRACTION_UNIT) uniform sampler2D previousRefraction;

// An exact (warped) reflection's fallback (PortalDraw::reflectionFallback): the reflection as
// the approximate camera sees it, shown where the exact image has nothing. Unwarped, so it is
// sampled where the point is, and projectively whatever the mapping.
layout(location = HAS_REFLECTION_FALLBACK_LOCATION) uniform bool hasReflectionFallback;
layout(location = REFLECTION_FALLBACK_MATRIX_LOCATION) uniform mat4 reflectionFallbackMatrix;
layout(location = REFLECTION_FALLBACK_RECT_LOCATION) uniform vec4 reflectionFallbackRect;
layout(binding = REFLECTION_FALLBACK_UNIT) uniform sampler2D reflectionFallback;
layout(binding = REFLECTION_FALLBACK_POINTS_UNIT) uniform sampler2D reflectionFallbackPoints;
// View::coverage: true in a view whose image's alpha says what share of each texel shows
// something (the colour premultiplied by it), which this fragment then writes as its alpha;
// bit 0 (reflection), bit 1 (refraction): the child image is such a view's.
layout(location = COVERAGE_OUTPUT_LOCATION) uniform bool coverageOutput;
layout(location = CHILD_COVERAGE_LOCATION) uniform int childCoverage;

// Where this point lands in the fallback's image (0 to 1 over it).
vec2 fallbackUv() {
    vec4 clip = reflectionFallbackMatrix * vec4(worldPosition, 1.0);
    return 0.5 * clip.xy / clip.w + 0.5;
}

// The alpha of each layer's image where this fragment last sampled it (1 where it has no
// coverage or none was sampled), for the coverage this fragment writes.
float sampledCoverage[2] = float[2](1.0, 1.0);

// A texel of a layer's image (filtered), premultiplied where it is a coverage view's: with the
// reflection's fallback, the fallback's image fills what it leaves uncovered.
vec3 filled(vec4 texel, int set, vec2 fallbackOffset) {
    if (((childCoverage >> set) & 1) == 0)
        return texel.rgb;
    // The fallback's lookup kept inside the portal's outline in its image (edge set 0).
    if (set == 0 && hasReflectionFallback)
        return texel.rgb +
               (1.0 - texel.a) *
                   texture(reflectionFallback,
                           inImage(reflectionFallback, reflectionFallbackRect,
                                   insidePortal(reflectionFallback, reflectionFallbackRect,
                                                fallbackUv(), 0)) +
                               fallbackOffset)
                       .rgb;
    sampledCoverage[set] = texel.a;
    return texel.rgb;
}

// A layer without a view (a path cut by a limit) is black, and in a coverage view shows
// nothing, so that the fallback above shows what its own view of the path does.
vec3 absent(int set) {
    if (coverageOutput)
        sampledCoverage[set] = 0.0;
    return vec3(0.0);
}

// What a layer's view shows at this point; black where there is none (a path that stopped sees
// black).
vec3 portalLayer(bool present, sampler2D image, vec4 rect, mat4 toClip, int set,
                 sampler2D previous, mat4 previousToClip, float previousWeight) {
    // An exact reflection's lookups are warped (no outline kept); edge set 0 is its fallback's.
    vec2 uv = portalCoord(toClip, set);
    if (set != 0 || !hasReflectionFallback)
        uv = insidePortal(image, rect, uv, set);
    vec3 c = present ? filled(texture(image, inImage(image, rect, uv)), set, vec2(0.0))
                     : absent(set);
#if FADE
    if (previousWeight > 0.0)
        c = mix(c,
                texture(previous, insidePortal(previous, vec4(0.0, 0.0, 1.0, 1.0),
                                               portalCoord(previousToClip, set), 2 + set))
                    .rgb,
                previousWeight);
#endif
    return c;
}

vec3 reflection() {
    return portalLayer(hasReflection, reflectionImage, reflectionRect, reflectionMatrix, 0,
                       previousReflection, previousReflectionMatrix, previousWeights.x);
}

vec3 refraction() {
    return portalLayer(hasRefraction, refractionImage, refractionRect, refractionMatrix, 1,
                       previousRefraction, previousRefractionMatrix, previousWeights.y);
}

// offset(reflection, ...) and offset(refraction, ...): the image `offset` (texture space) away
// from where this point lands in it; no fade (the lookup wanders anyway).
vec3 reflectionAt(vec2 offset) {
    vec2 uv = inImage(reflectionImage, reflectionRect, portalCoord(reflectionMatrix, 0) + offset);
    return hasReflection ? filled(texture(reflectionImage, uv), 0, offset) : absent(0);
}

vec3 refractionAt(vec2 offset) {
    vec2 uv = inImage(refractionImage, refractionRect, portalCoord(refractionMatrix, 1) + offset);
    return hasRefraction ? filled(texture(refractionImage, uv), 1, offset) : absent(1);
}

// blur(reflection, r) and blur(refraction, r): the image's mip level r × (its levels − 1), so
// that r = 1 is its average; an image without a chain (a kept one made before) is sharp. An
// image with a chain has its texture to itself (never in an atlas).
vec3 blurred(bool present, sampler2D image, mat4 toClip, int set, float roughness) {
    if (!present)
        return absent(set);
    float lod = clamp(roughness, 0.0, 1.0) * float(textureQueryLevels(image) - 1);
    return filled(textureLod(image, portalCoord(toClip, set), lod), set, vec2(0.0));
}

vec3 reflectionBlurred(float roughness) {
    return blurred(hasReflection, reflectionBlur, reflectionMatrix, 0, roughness);
}

vec3 refractionBlurred(float roughness) {
    return blurred(hasRefraction, refractionBlur, refractionMatrix, 1, roughness);
}

// Whether the edge from `a` to `b` (the points of neighbouring texels) steps along one surface
// rather than jumping across a silhouette: it is at most twice as long as the steps beyond its
// ends, from `before` to `a` and from `b` to `after`. (Within the four texels alone an object
// parallel to a wall behind it would look like one slanted surface.)
bool smoothEdge(vec4 before, vec4 a, vec4 b, vec4 after) {
    return distance(a.xyz, b.xyz) <=
           2.0 * min(distance(before.xyz, a.xyz), distance(b.xyz, after.xyz));
}

// The point a child view shows at `uv` of its image, marked as seen through a portal. Its
// colour there is the bilinear blend of four texels, and so is its point where their edges
// step along one surface (smoothEdge) and the texels around them all have points with the
// same flags: a texel's point alone is up to half a texel off, a third of a pixel on average
// at a texel a pixel. Elsewhere a blend of points would be a point on no surface, and the
// nearest texel's is taken.
vec4 childPoint(sampler2D points, vec4 imageRect, bool present, vec2 uv) {
    if (!present)
        return vec4(0.0, 0.0, 0.0, float(THROUGH_PORTAL_FLAG));
    vec4 rect = imageRect * vec2(textureSize(points, 0)).xyxy; // texels
    ivec2 origin = ivec2(rect.xy + 0.5), size = ivec2(rect.zw + 0.5);
    ivec2 nearest = clamp(ivec2(uv * vec2(size)), ivec2(0), size - 1);
    vec4 p = texelFetch(points, origin + nearest, 0);
    // The four texels bilinear filtering takes at uv (t[1..2][1..2]) and a ring around them,
    // all inside the image; their weights w.
    vec2 f = uv * vec2(size) - 0.5;
    ivec2 first = ivec2(floor(f)) - 1;
    vec2 w = f - floor(f);
    bool oneSurface = all(greaterThanEqual(first, ivec2(0))) &&
                      all(lessThan(first + 3, size)) &&
                      mod(p.w, float(THROUGH_PORTAL_FLAG)) >= float(HAS_POINT_FLAG);
    if (oneSurface) {
        vec4 t[4][4]; // [y][x]; the ring's corners take no part
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) {
                if ((x == 0 || x == 3) && (y == 0 || y == 3))
                    continue;
                t[y][x] = texelFetch(points, origin + first + ivec2(x, y), 0);
                oneSurface = oneSurface && t[y][x].w == p.w;
            }
        for (int i = 1; i <= 2; ++i)
            oneSurface = oneSurface && smoothEdge(t[i][0], t[i][1], t[i][2], t[i][3]) &&
                         smoothEdge(t[0][i], t[1][i], t[2][i], t[3][i]);
        if (oneSurface)
            p.xyz = mix(mix(t[1][1].xyz, t[1][2].xyz, w.x), mix(t[2][1].xyz, t[2][2].xyz, w.x),
                        w.y);
    }
    // Its own has-point flag kept, the through-portal flag set.
    return vec4(p.xyz, mod(p.w, float(THROUGH_PORTAL_FLAG)) + float(THROUGH_PORTAL_FLAG));
}

// The reflection's point; where its exact view has none (a chain with no path), the
// fallback's.
vec4 reflectionPoint() {
    vec4 p = childPoint(reflectionPoints, reflectionRect, hasReflection,
                        portalCoord(reflectionMatrix, 0));
    if (hasReflectionFallback && mod(p.w, float(THROUGH_PORTAL_FLAG)) < float(HAS_POINT_FLAG))
        p = childPoint(reflectionFallbackPoints, reflectionFallbackRect, true, fallbackUv());
    return p;
}

// The material's layer expression, this pass of it (render/layer_glsl.cpp, appended to this
// file), over what main sets here: B, the shading normal, and the Fresnel term of glass.
vec4 layerBase;
vec3 layerNormal;
float layerFresnel;
vec4 layerColour();

void main() {
    vec4 base = baseColorFactor * vertexColor;
#if TEXTURED
    base *= texture(baseColorTexture, texCoord);
#endif
#ifdef WARPED_VIEW
    for (int i = 0; i < volumePlaneCount; ++i)
        if (dot(volumePlanes[i], vec4(worldPosition, 1.0)) > 0.0)
            discard;
#endif
    layerBase = base;
#if SHADING == SHADING_BASE_COLOUR || SHADING == SHADING_LIT
    vec3 n = normalize(worldNormal);
    if (doubleSided && !gl_FrontFacing)
        n = -n;
    layerNormal = n;
#else
    layerNormal = facingNormal;
#endif
#if SHADING == SHADING_GLASS
    float cos1 = abs(dot(normalize(incidentDirection), facingNormal));
    float f = fresnelReflectance(fresnelMode, cos1, nNear, nFar);
    layerFresnel = f;
#endif
    fragColor = layerColour();
    if (coverageOutput) {
        // What share of this fragment shows something: its layers' images' (all of them for
        // other surfaces), weighed as glass weighs them (Fresnel and transmission).
#if SHADING == SHADING_MIRROR
        fragColor.a = sampledCoverage[0];
#elif SHADING == SHADING_GLASS
        float seen = hasRefraction && f < 1.0
            ? mix(sampledCoverage[1], sampledCoverage[0], f) : sampledCoverage[0];
        fragColor.a = 1.0 - transmission * (1.0 - seen);
#else
        fragColor.a = 1.0;
#endif
    }
#if WRITE_POINTS && SHADING == SHADING_MIRROR
    fragPoint = reflectionPoint();
#elif WRITE_POINTS && SHADING == SHADING_GLASS
    // The path goes on through the surface, unless this pixel's own ray is totally reflected
    // (f = 1) or the face has no refraction view: then the reflection's point.
    fragPoint = hasRefraction && f < 1.0
        ? childPoint(refractionPoints, refractionRect, true, portalCoord(refractionMatrix, 1))
        : reflectionPoint();
#elif WRITE_POINTS
    fragPoint = vec4(worldPosition, float(HAS_POINT_FLAG));
#endif
}
