#pragma once
// Top-down previews of a terrain: a height map with a colour scale, the course line, the start and
// the goal mark, pits in dark grey, edges in black. Other modules draw on the same canvas (the
// planner's footholds) through world coordinates; OpenCV stays inside the terrain module.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gecco/terrain/terrain.hpp"

namespace gecco::terrain {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// 8-bit RGB pixels, row-major, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< 3 * width * height
  Rgb at(int col, int row) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(row) * width + col);
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};

struct PreviewOptions {
  double pixels_per_metre = 100.0;
  double margin = 0.4;     ///< world margin around the course, m
  bool draw_edges = true;  ///< SurfaceMap edges in black
  std::string title;       ///< default: the terrain's name
};

class PreviewCanvas {
 public:
  /// Renders the height map of `terrain` (the terrain need not outlive the canvas).
  explicit PreviewCanvas(const Terrain& terrain, const PreviewOptions& options = {});
  ~PreviewCanvas();
  PreviewCanvas(PreviewCanvas&&) noexcept;
  PreviewCanvas& operator=(PreviewCanvas&&) noexcept;

  /// Pixel (column, row) of a world point; x grows to the right, y upwards.
  Vec2 toPixel(const Vec2& p_W) const;
  void drawCircle(const Vec2& p_W, double radius_m, Rgb color, bool filled = true);
  void drawLine(const Vec2& a_W, const Vec2& b_W, Rgb color, int thickness_px = 1);
  void drawText(const Vec2& p_W, const std::string& text, Rgb color, double scale = 0.4);
  const RgbImage& image() const;
  /// Throws gecco::Error naming the path when it cannot be written.
  void writePng(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A side view of a terrain: its vertical cut along the course (x to the right, z up, one scale),
/// solid below the surface, pits hatched, for drawing a trial's base and feet over it.
struct ProfileOptions {
  double pixels_per_metre = 200.0;
  double x_min = -0.5, x_max = 5.5;  ///< window along the course, m
  double y = 0.0;                    ///< lateral offset of the cut, m
  double z_above = 0.9;              ///< room above the highest surface in the window, m
  double z_below = 0.3;              ///< room below the lowest walkable surface (deeper pits are cut), m
  std::string title;                 ///< default: the terrain's name and the cut's y
};

class ProfileCanvas {
 public:
  explicit ProfileCanvas(const Terrain& terrain, const ProfileOptions& options = {});
  ~ProfileCanvas();
  ProfileCanvas(ProfileCanvas&&) noexcept;
  ProfileCanvas& operator=(ProfileCanvas&&) noexcept;

  /// Pixel (column, row) of a point (x, z) of the cut.
  Vec2 toPixel(const Vec2& xz) const;
  void drawCircle(const Vec2& xz, double radius_m, Rgb color, bool filled = true);
  void drawLine(const Vec2& a_xz, const Vec2& b_xz, Rgb color, int thickness_px = 1);
  /// Text at the top-left corner of the drawing, below the title, one line per call.
  void addNote(const std::string& text, Rgb color);
  const RgbImage& image() const;
  void writePng(const std::filesystem::path& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A colour-bar height label, m, signed to 2 decimals: "+0.25", "-0.10"; a height that prints as zero
/// is "0.00" (printf gives "-0.00" for -0.001, which reads as a bug on a legend).
std::string heightLabel(double height_m);

/// The preview of a terrain, written as PNG.
void writePreviewPng(const Terrain& terrain, const std::filesystem::path& path, const PreviewOptions& options = {});

}  // namespace gecco::terrain
