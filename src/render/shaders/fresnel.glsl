// fresnelReflectance() of src/math/portal_math.cpp in float: light from index n1 into n2 at
// cos θ1 = `cos1`, by `mode` (FRESNEL_SCHLICK, FRESNEL_EXACT, FRESNEL_NONE); 1 under total
// internal reflection in every mode. Used by surface.frag; a GL test
// (ShaderFiles.GlslFresnelIsTheCppOne) holds it to the C++ one.
float fresnelReflectance(int mode, float cos1, float n1, float n2) {
    float eta = n1 / n2;
    float k = 1.0 - eta * eta * (1.0 - cos1 * cos1);
    if (k < 0.0)
        return 1.0; // total internal reflection
    float cos2 = sqrt(k);
    if (mode == FRESNEL_NONE)
        return 0.0;
    if (mode == FRESNEL_EXACT) {
        float rs = (n1 * cos1 - n2 * cos2) / (n1 * cos1 + n2 * cos2);
        float rp = (n2 * cos1 - n1 * cos2) / (n2 * cos1 + n1 * cos2);
        return 0.5 * (rs * rs + rp * rp);
    }
    float c = n1 <= n2 ? cos1 : cos2; // Schlick's cosine on the less dense side
    float f0 = (n1 - n2) / (n1 + n2);
    f0 *= f0;
    return f0 + (1.0 - f0) * pow(1.0 - clamp(c, 0.0, 1.0), 5.0);
}
