#include "macsi/sim/internal/offscreen_renderer.h"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include "macsi/common/error.h"

namespace macsi::sim::internal {

OffscreenRenderer::OffscreenRenderer(const mjModel* m, int max_width, int max_height)
    : buffer_width_(max_width), buffer_height_(max_height) {
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx) Fail("cannot create an OSMesa GL context for offscreen rendering");
  gl_context_ = ctx;
  gl_buffer_.resize(static_cast<size_t>(buffer_width_) * buffer_height_ * 4);
  MakeCurrent();
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjr_defaultContext(&context_);
  mjv_makeScene(m, &scene_, 2000);
  mjr_makeContext(m, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) Fail("offscreen framebuffer not supported by the GL driver");
  // what a camera sees: no sites, joints, contact markers, shadows, reflections or skybox
  for (int i = 0; i < mjNGROUP; ++i) option_.sitegroup[i] = 0;
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  scene_.flags[mjRND_SKYBOX] = 0;
  scene_.flags[mjRND_FOG] = 0;
  camera_.type = mjCAMERA_FIXED;
  // Textures are minified from the nearest mipmap level with bilinear filtering instead of
  // MuJoCo's trilinear default: on llvmpipe texturing the table is a large share of a frame, and
  // the camera sees the table at nearly one scale.
  for (int i = 0; i < context_.ntexture; ++i) {
    const GLenum target = context_.textureType[i] == mjTEXTURE_2D ? GL_TEXTURE_2D : GL_TEXTURE_CUBE_MAP;
    glBindTexture(target, context_.texture[i]);
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  MakeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  OSMesaDestroyContext(static_cast<OSMesaContext>(gl_context_));
}

void OffscreenRenderer::MakeCurrent() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(gl_context_), gl_buffer_.data(), GL_UNSIGNED_BYTE,
                         buffer_width_, buffer_height_)) {
    Fail("cannot make the OSMesa GL context current");
  }
}

void OffscreenRenderer::Render(const mjModel* m, mjData* d, int camid, int width, int height,
                               bool segmentation, uint8_t* rgb, float* depth) {
  MACSI_CHECK(width <= context_.offWidth && height <= context_.offHeight, "render size ", width, "x",
              height, " exceeds the offscreen buffer ", context_.offWidth, "x", context_.offHeight);
  MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  camera_.fixedcamid = camid;
  scene_.flags[mjRND_SEGMENT] = segmentation;
  scene_.flags[mjRND_IDCOLOR] = segmentation;
  mjv_updateScene(m, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport{0, 0, width, height};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(rgb, depth, viewport, &context_);
}

int OffscreenRenderer::GeomOfSegment(int segid) const {
  if (segid < 0 || segid >= scene_.ngeom) return -1;
  const mjvGeom& g = scene_.geoms[segid];
  return g.objtype == mjOBJ_GEOM ? g.objid : -1;
}

}  // namespace macsi::sim::internal
