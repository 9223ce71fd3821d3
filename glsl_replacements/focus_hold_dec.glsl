// Seeking the focus through a saturated context (only while lines are drawn over the image: see
// focus_saturation.glsl).
vec4 fc_held = vec4(0.0);      // the saturated context, set aside while the focus is sought
bool fc_holding = false;       // fc_held holds the ray's colour
