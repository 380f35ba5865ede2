// The material layers of docs/shading.md "Material layers": KHR_materials_specular (the
// dielectric F0's colour and the specular weight), KHR_materials_clearcoat (a mirror coat of ior
// 1.5 over the base) and KHR_materials_volume (Beer-Lambert absorption inside). shade.comp calls
// these only where a layer's variant is compiled in and the material has the layer's bit.
// Needs surface.glsl first.

// KHR_materials_specular at the hit: rgb = specularColorFactor * specularColorTexture.rgb,
// a = specularFactor * specularTexture.a.
vec4 specularLayer(SceneRefs refs, Material m, uint prim, float u, float v, float coneWidth, float cosGeo, float worldArea) {
    vec3 color = m.specularColor * materialTexture(refs, m.specularColorTexture, prim, u, v, coneWidth, cosGeo, worldArea, false).rgb;
    float weight = m.specular * materialTexture(refs, m.specularTexture, prim, u, v, coneWidth, cosGeo, worldArea, false).a;
    return vec4(color, weight);
}

// The specular lobe's Fresnel with the layer: the dielectric part Schlick's at
// min(f0d * color, 1) times the weight, the metallic part Schlick's at the base colour.
vec3 specularFresnel(vec4 layer, float f0d, vec3 base, float metallic, float c5) {
    vec3 f0 = min(vec3(f0d) * layer.rgb, vec3(1.0));
    return mix(layer.a * (f0 + (1.0 - f0) * c5), base + (1.0 - base) * c5, metallic);
}

// KHR_materials_clearcoat at the hit: x = clearcoatFactor * clearcoatTexture.r,
// y = clearcoatRoughnessFactor * clearcoatRoughnessTexture.g.
vec2 clearcoatLayer(SceneRefs refs, Material m, uint prim, float u, float v, float coneWidth, float cosGeo, float worldArea) {
    float coat = m.clearcoat * materialTexture(refs, m.clearcoatTexture, prim, u, v, coneWidth, cosGeo, worldArea, false).r;
    float rough = m.clearcoatRoughness *
                  materialTexture(refs, m.clearcoatRoughnessTexture, prim, u, v, coneWidth, cosGeo, worldArea, false).g;
    return vec2(coat, rough);
}

// KHR_materials_volume: what is left of a ray that travelled `distance` inside (Beer-Lambert,
// the absorption coefficient -ln(attenuationColor) / attenuationDistance, computed at import).
vec3 volumeTransmittance(Material m, float distance) { return exp(-m.attenuation * distance); }
bool hasVolume(Material m) { return (m.layers & kLayerVolume) != 0u && m.transmission > 0.0; }
