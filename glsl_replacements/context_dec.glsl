// This ray's step as a multiple of in_sampleDistance: 1 unless per-ray step control
// (step_dec.glsl) changes it.
float fc_rayStep = 1.0;
