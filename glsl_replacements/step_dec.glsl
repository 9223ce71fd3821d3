// Per-ray step control (time-critical and adaptive sampling): this ray marches at
// fc_rayStep * in_sampleDistance. The transfer functions are built for in_sampleDistance, so
// each context sample's opacity is corrected for the step, a = 1 - (1 - a0)^fc_rayStep
// (context_opacity_step.glsl).

// Continue the ray from g_dataPos with steps of `factor` * in_sampleDistance; VTK's step count
// to the ray's end is recomputed.
void fc_setRayStep(float factor)
{
  g_dirStep *= factor / fc_rayStep;
  g_lengthStep = length(g_dirStep);
  g_terminatePointMax = g_currentT + length(g_terminatePos.xyz - g_dataPos.xyz) / g_lengthStep;
  fc_rayStep = factor;
}
