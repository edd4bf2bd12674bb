// Texture::sample is inline in texture.hpp (called once per pixel by the renderer).
#include "evrace/sim/texture.hpp"
