// Shadows off: every focus hit is fully lit.
float fc_shadow(vec3 p, vec3 L, float lightMM)
{
  return 1.0;
}
