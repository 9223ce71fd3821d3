// Image-space adaptive sampling (thesis §4.3): rays through pixels that were unimportant in the
// previous frame (fc_importance, an app-owned R8 texture: 1 important, 0 not) march at
// fc_lowRatio times the step; one whose alpha reaches fc_alphaThreshold goes back and continues
// at the high rate (the correction, Algorithm 1). fc_importance is declared as an int custom
// uniform (its texture unit) and turned into a sampler by a post replacement.
bool fc_lowRate = false;     // this ray marches at the low rate
bool fc_corrected = false;   // it started low and was switched to the high rate
vec4 fc_prevColor = vec4(0.0);  // g_fragColor before the previous sample was composited
vec3 fc_prevPos = vec3(0.0);    // the previous sample's position
vec4 fc_backColor = vec4(0.0);  // the same one sample earlier
vec3 fc_backPos = vec3(0.0);

// Switch a low-rate ray to the high rate from position p.
void fc_correct(vec3 p)
{
  g_dataPos = p;
  fc_lowRate = false;
  fc_corrected = true;
  fc_setRayStep(fc_stepScale);
}
