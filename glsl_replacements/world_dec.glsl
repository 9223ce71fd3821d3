// Texture coordinates -> world (LPS mm) of this volume, for the focus region and the clip
// planes: VTK's dataset and volume matrices without the point-data half-texel adjustment that
// the texture coordinates carry. Set once per ray (world_init.glsl).
mat4 fc_texToWorld;
