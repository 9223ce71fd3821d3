// This ray's step as a multiple of in_sampleDistance: 1 unless per-ray step control
// (step_dec.glsl) changes it.
float fc_rayStep = 1.0;

// Context: desaturation of each context sample's colour towards its Rec. 709 grey.
vec4 fc_contextColor(vec4 c)
{
  float grey = dot(c.rgb, vec3(0.2126, 0.7152, 0.0722));
  return vec4(mix(c.rgb, vec3(grey), fc_desaturation), c.a);
}
