// The handbook's Phong terms in view space: ambient + diffuse (Lambert) + specular.
// Returns the light power; shininess 40 in the handbook. specular 0 gives plain Lambert.
float phong_light(vec3 normal, vec3 position, vec3 light_position,
                  float ambient, float diffuse, float specular, float shininess) {
    vec3 n = normalize(normal);
    vec3 from_texel_to_light = normalize(light_position - position);
    float diffuse_power = diffuse * max(dot(n, from_texel_to_light), 0.0);
    vec3 reflection = normalize(reflect(-from_texel_to_light, n));
    vec3 from_texel_to_eye = normalize(-position);
    float specular_dot = max(dot(reflection, from_texel_to_eye), 0.0);
    float specular_power = 0.0;
    // pow(0, s) is undefined for s <= 0 and the handbook guards the zero case, as here.
    if (specular_dot > 0.0 && specular > 0.0) {
        specular_power = specular * clamp(pow(specular_dot, shininess), 0.0, 1.0);
    }
    return ambient + diffuse_power + specular_power;
}
