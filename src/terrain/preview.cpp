// Top-down previews with OpenCV. The canvas keeps RGB pixels in an RgbImage and wraps them in a
// cv::Mat header for drawing, so no OpenCV type reaches a public header.
#include "gecco/terrain/preview.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gecco/core/error.hpp"

namespace gecco::terrain {

namespace {

constexpr int kTitleH = 28;   // title bar above the map
constexpr int kLegendW = 120; // colour scale right of the map
constexpr int kFooterH = 20;  // axis labels below the map

cv::Scalar sc(Rgb c) { return cv::Scalar(c.r, c.g, c.b); }  // the Mat holds RGB

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

struct PreviewCanvas::Impl {
  RgbImage img;
  double ppm = 100.0;
  double x_min = 0.0, y_max = 0.0;
  int map_w = 0, map_h = 0;
  cv::Mat mat() { return cv::Mat(img.height, img.width, CV_8UC3, img.pixels.data()); }
  cv::Point px(const Vec2& p) const {
    return cv::Point(static_cast<int>(std::lround((p.x() - x_min) * ppm)),
                     kTitleH + static_cast<int>(std::lround((y_max - p.y()) * ppm)));
  }
};

PreviewCanvas::PreviewCanvas(const Terrain& t, const PreviewOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.ppm = o.pixels_per_metre > 0 ? o.pixels_per_metre : 100.0;
  const Course& c = t.course;
  const double y_half = std::max(c.half_width, 0.5) + o.margin;
  I.x_min = -c.start_behind - o.margin;
  const double x_max = c.length + o.margin;
  I.y_max = y_half;
  I.map_w = std::max(1, static_cast<int>(std::ceil((x_max - I.x_min) * I.ppm)));
  I.map_h = std::max(1, static_cast<int>(std::ceil(2.0 * y_half * I.ppm)));
  I.img.width = I.map_w + kLegendW;
  I.img.height = kTitleH + I.map_h + kFooterH;
  I.img.pixels.assign(3 * static_cast<std::size_t>(I.img.width) * I.img.height, 255);
  cv::Mat M = I.mat();

  // Heights at pixel centres; the colour range spans walkable tops only (pits get their own colour).
  const SurfaceMap& s = t.surface;
  std::vector<double> z(static_cast<std::size_t>(I.map_w) * I.map_h, NAN);
  std::vector<std::uint8_t> pit(z.size(), 0);
  double lo = INFINITY, hi = -INFINITY;
  for (int r = 0; r < I.map_h; ++r) {
    const double y = I.y_max - (r + 0.5) / I.ppm;
    for (int col = 0; col < I.map_w; ++col) {
      const double x = I.x_min + (col + 0.5) / I.ppm;
      const auto h = s.raycastDown(x, y, INFINITY);
      if (!h) continue;
      const std::size_t i = static_cast<std::size_t>(r) * I.map_w + col;
      z[i] = h->p_W.z();
      if (h->kind == SurfaceKind::Pit) {
        pit[i] = 1;
        continue;
      }
      lo = std::min(lo, z[i]);
      hi = std::max(hi, z[i]);
    }
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  if (hi - lo < 0.05) {  // flat: centre a 10 cm scale on it
    const double m = 0.5 * (lo + hi);
    lo = m - 0.05;
    hi = m + 0.05;
  }
  cv::Mat grey(I.map_h, I.map_w, CV_8UC1);
  for (int r = 0; r < I.map_h; ++r)
    for (int col = 0; col < I.map_w; ++col) {
      const double v = z[static_cast<std::size_t>(r) * I.map_w + col];
      grey.at<std::uint8_t>(r, col) =
          std::isnan(v) ? 0 : static_cast<std::uint8_t>(std::clamp((v - lo) / (hi - lo), 0.0, 1.0) * 255.0 + 0.5);
    }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_VIRIDIS);
  cv::cvtColor(colour, colour, cv::COLOR_BGR2RGB);
  for (int r = 0; r < I.map_h; ++r)
    for (int col = 0; col < I.map_w; ++col) {
      const std::size_t i = static_cast<std::size_t>(r) * I.map_w + col;
      cv::Vec3b& dst = M.at<cv::Vec3b>(kTitleH + r, col);
      if (std::isnan(z[i])) dst = cv::Vec3b(0, 0, 0);
      else if (pit[i]) dst = ((r + col) / 6) % 2 ? cv::Vec3b(45, 45, 45) : cv::Vec3b(70, 30, 30);  // hatched
      else dst = colour.at<cv::Vec3b>(r, col);
    }

  if (o.draw_edges) {
    for (const auto& e : s.edges()) {
      const bool pit_edge = e.surface_id >= 0 && e.surface_id < static_cast<int>(t.geometry.boxes.size()) &&
                            t.geometry.boxes[e.surface_id].kind == SurfaceKind::Pit;
      if (!pit_edge) cv::line(M, I.px(e.a), I.px(e.b), cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
  }
  // Course line, start and goal.
  for (double x = -c.start_behind; x < c.length; x += 0.2) {
    cv::line(M, I.px(Vec2(x, 0)), I.px(Vec2(std::min(x + 0.1, c.length), 0)), cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  const Rgb red{230, 30, 30}, white{255, 255, 255};
  cv::line(M, I.px(Vec2(c.goal_distance, -y_half)), I.px(Vec2(c.goal_distance, y_half)), sc(red), 2);
  cv::putText(M, fmt("%.0f m goal", c.goal_distance), I.px(Vec2(c.goal_distance, y_half)) + cv::Point(4, 14),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, sc(red), 1, cv::LINE_AA);
  cv::circle(M, I.px(Vec2(0, 0)), 5, sc(white), 2, cv::LINE_AA);
  cv::putText(M, "start", I.px(Vec2(0, 0)) + cv::Point(-18, -9), cv::FONT_HERSHEY_SIMPLEX, 0.4, sc(white), 1,
              cv::LINE_AA);
  // Metre ticks below the map.
  for (int xm = static_cast<int>(std::ceil(I.x_min)); xm <= static_cast<int>(x_max); ++xm) {
    const cv::Point p = I.px(Vec2(xm, -y_half));
    cv::line(M, p, p + cv::Point(0, 5), cv::Scalar(0, 0, 0), 1);
    cv::putText(M, std::to_string(xm), p + cv::Point(-4, 17), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  // Title.
  const std::string title = o.title.empty() ? t.name : o.title;
  cv::putText(M, title, cv::Point(6, 19), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);

  // Legend: a vertical colour bar from lo (bottom) to hi (top), and the pit swatch.
  const int bx = I.map_w + 14, bw = 18, by0 = kTitleH + 18, by1 = kTitleH + std::max(60, I.map_h - 40);
  for (int r = by0; r <= by1; ++r) {
    const double f = 1.0 - double(r - by0) / std::max(1, by1 - by0);
    cv::Mat one(1, 1, CV_8UC1, cv::Scalar(static_cast<int>(f * 255.0 + 0.5))), rgb;
    cv::applyColorMap(one, rgb, cv::COLORMAP_VIRIDIS);
    const cv::Vec3b bgr = rgb.at<cv::Vec3b>(0, 0);
    cv::line(M, cv::Point(bx, r), cv::Point(bx + bw, r), cv::Scalar(bgr[2], bgr[1], bgr[0]), 1);
  }
  cv::rectangle(M, cv::Point(bx, by0), cv::Point(bx + bw, by1), cv::Scalar(0, 0, 0), 1);
  cv::putText(M, "height m", cv::Point(I.map_w + 6, kTitleH + 10), cv::FONT_HERSHEY_SIMPLEX, 0.38,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (int k = 0; k <= 4; ++k) {
    const double v = hi - (hi - lo) * k / 4.0;
    const int r = by0 + (by1 - by0) * k / 4;
    cv::line(M, cv::Point(bx + bw, r), cv::Point(bx + bw + 4, r), cv::Scalar(0, 0, 0), 1);
    cv::putText(M, heightLabel(v), cv::Point(bx + bw + 6, r + 4), cv::FONT_HERSHEY_SIMPLEX, 0.36,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  const int py = std::min(by1 + 12, I.img.height - 20);
  cv::rectangle(M, cv::Point(bx, py), cv::Point(bx + bw, py + 10), cv::Scalar(70, 30, 30), cv::FILLED);
  cv::putText(M, fmt("pit %.2f", c.pit_floor_z), cv::Point(bx + bw + 4, py + 9), cv::FONT_HERSHEY_SIMPLEX, 0.36,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

std::string heightLabel(double height_m) {
  const std::string s = fmt("%+.2f", height_m);
  return s == "+0.00" || s == "-0.00" ? "0.00" : s;
}

PreviewCanvas::~PreviewCanvas() = default;
PreviewCanvas::PreviewCanvas(PreviewCanvas&&) noexcept = default;
PreviewCanvas& PreviewCanvas::operator=(PreviewCanvas&&) noexcept = default;

Vec2 PreviewCanvas::toPixel(const Vec2& p_W) const {
  return Vec2((p_W.x() - impl_->x_min) * impl_->ppm, kTitleH + (impl_->y_max - p_W.y()) * impl_->ppm);
}

void PreviewCanvas::drawCircle(const Vec2& p_W, double radius_m, Rgb color, bool filled) {
  cv::Mat M = impl_->mat();
  const int r = std::max(1, static_cast<int>(std::lround(radius_m * impl_->ppm)));
  cv::circle(M, impl_->px(p_W), r, sc(color), filled ? cv::FILLED : 1, cv::LINE_AA);
}

void PreviewCanvas::drawLine(const Vec2& a_W, const Vec2& b_W, Rgb color, int thickness_px) {
  cv::Mat M = impl_->mat();
  cv::line(M, impl_->px(a_W), impl_->px(b_W), sc(color), std::max(1, thickness_px), cv::LINE_AA);
}

void PreviewCanvas::drawText(const Vec2& p_W, const std::string& text, Rgb color, double scale) {
  cv::Mat M = impl_->mat();
  cv::putText(M, text, impl_->px(p_W), cv::FONT_HERSHEY_SIMPLEX, scale, sc(color), 1, cv::LINE_AA);
}

const RgbImage& PreviewCanvas::image() const { return impl_->img; }

namespace {

void writeRgbPng(const RgbImage& img, const std::filesystem::path& path) {
  RgbImage copy = img;
  cv::Mat rgb(copy.height, copy.width, CV_8UC3, copy.pixels.data()), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), bgr);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw Error(path.string() + ": cannot write PNG");
}

}  // namespace

void PreviewCanvas::writePng(const std::filesystem::path& path) const { writeRgbPng(impl_->img, path); }

// ---- side view --------------------------------------------------------------------------------

struct ProfileCanvas::Impl {
  RgbImage img;
  double ppm = 200.0;
  double x_min = 0.0, z_max = 0.0;
  int notes = 0;
  cv::Mat mat() { return cv::Mat(img.height, img.width, CV_8UC3, img.pixels.data()); }
  cv::Point px(const Vec2& p) const {
    return cv::Point(static_cast<int>(std::lround((p.x() - x_min) * ppm)),
                     kTitleH + static_cast<int>(std::lround((z_max - p.y()) * ppm)));
  }
};

ProfileCanvas::ProfileCanvas(const Terrain& t, const ProfileOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.ppm = o.pixels_per_metre > 0 ? o.pixels_per_metre : 200.0;
  const double x_max = std::max(o.x_max, o.x_min + 0.1);
  I.x_min = o.x_min;
  const int w = std::max(1, static_cast<int>(std::ceil((x_max - o.x_min) * I.ppm)));
  // The surface under every column; the vertical range spans the walkable tops in the window.
  std::vector<double> top(static_cast<std::size_t>(w), NAN);
  std::vector<std::uint8_t> pit(top.size(), 0);
  double lo = INFINITY, hi = -INFINITY;
  for (int col = 0; col < w; ++col) {
    const auto h = t.surface.raycastDown(o.x_min + (col + 0.5) / I.ppm, o.y, INFINITY);
    if (!h) continue;
    top[col] = h->p_W.z();
    pit[col] = h->kind == SurfaceKind::Pit;
    if (pit[col]) continue;
    lo = std::min(lo, top[col]);
    hi = std::max(hi, top[col]);
  }
  if (!std::isfinite(lo)) lo = hi = 0.0;
  I.z_max = hi + o.z_above;
  const double z_min = lo - o.z_below;
  const int h = std::max(1, static_cast<int>(std::ceil((I.z_max - z_min) * I.ppm)));
  I.img.width = w;
  I.img.height = kTitleH + h + kFooterH;
  I.img.pixels.assign(3 * static_cast<std::size_t>(I.img.width) * I.img.height, 255);
  cv::Mat M = I.mat();
  for (int col = 0; col < w; ++col) {
    if (std::isnan(top[col])) continue;
    const int r0 = std::clamp(I.px(Vec2(0, top[col])).y, kTitleH, kTitleH + h);
    for (int r = r0; r < kTitleH + h; ++r)
      M.at<cv::Vec3b>(r, col) = pit[col] ? (((r + col) / 6) % 2 ? cv::Vec3b(45, 45, 45) : cv::Vec3b(70, 30, 30))
                                         : cv::Vec3b(190, 190, 190);
    if (r0 < kTitleH + h) M.at<cv::Vec3b>(r0, col) = cv::Vec3b(0, 0, 0);  // the surface line
  }
  const Course& c = t.course;
  const Rgb red{230, 30, 30};
  if (c.goal_distance >= o.x_min && c.goal_distance <= x_max) {
    cv::line(M, I.px(Vec2(c.goal_distance, z_min)), I.px(Vec2(c.goal_distance, I.z_max)), sc(red), 2);
    cv::putText(M, fmt("%.0f m goal", c.goal_distance), I.px(Vec2(c.goal_distance, I.z_max)) + cv::Point(4, 14),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, sc(red), 1, cv::LINE_AA);
  }
  // Ticks every 0.5 m along x below the drawing, every 0.2 m of height at its left border.
  for (int k = static_cast<int>(std::ceil(2.0 * o.x_min)); k <= static_cast<int>(std::floor(2.0 * x_max)); ++k) {
    const cv::Point p = I.px(Vec2(0.5 * k, z_min));
    cv::line(M, p, p + cv::Point(0, 5), cv::Scalar(0, 0, 0), 1);
    cv::putText(M, fmt("%.1f", 0.5 * k), p + cv::Point(-8, 17), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(0, 0, 0),
                1, cv::LINE_AA);
  }
  for (int k = static_cast<int>(std::ceil(5.0 * z_min)); k <= static_cast<int>(std::floor(5.0 * I.z_max)); ++k) {
    const cv::Point p = I.px(Vec2(o.x_min, 0.2 * k));
    cv::line(M, p, p + cv::Point(5, 0), cv::Scalar(0, 0, 0), 1);
    cv::putText(M, fmt("%+.1f", 0.2 * k), p + cv::Point(7, 4), cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  const std::string title = o.title.empty() ? t.name + fmt(" (side view at y = %+.2f m)", o.y) : o.title;
  cv::putText(M, title, cv::Point(6, 19), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

ProfileCanvas::~ProfileCanvas() = default;
ProfileCanvas::ProfileCanvas(ProfileCanvas&&) noexcept = default;
ProfileCanvas& ProfileCanvas::operator=(ProfileCanvas&&) noexcept = default;

Vec2 ProfileCanvas::toPixel(const Vec2& xz) const {
  return Vec2((xz.x() - impl_->x_min) * impl_->ppm, kTitleH + (impl_->z_max - xz.y()) * impl_->ppm);
}

void ProfileCanvas::drawCircle(const Vec2& xz, double radius_m, Rgb color, bool filled) {
  cv::Mat M = impl_->mat();
  const int r = std::max(1, static_cast<int>(std::lround(radius_m * impl_->ppm)));
  cv::circle(M, impl_->px(xz), r, sc(color), filled ? cv::FILLED : 1, cv::LINE_AA);
}

void ProfileCanvas::drawLine(const Vec2& a_xz, const Vec2& b_xz, Rgb color, int thickness_px) {
  cv::Mat M = impl_->mat();
  cv::line(M, impl_->px(a_xz), impl_->px(b_xz), sc(color), std::max(1, thickness_px), cv::LINE_AA);
}

void ProfileCanvas::addNote(const std::string& text, Rgb color) {
  cv::Mat M = impl_->mat();
  cv::putText(M, text, cv::Point(50, kTitleH + 16 + 16 * impl_->notes++), cv::FONT_HERSHEY_SIMPLEX, 0.42, sc(color), 1,
              cv::LINE_AA);
}

const RgbImage& ProfileCanvas::image() const { return impl_->img; }

void ProfileCanvas::writePng(const std::filesystem::path& path) const { writeRgbPng(impl_->img, path); }

void writePreviewPng(const Terrain& terrain, const std::filesystem::path& path, const PreviewOptions& options) {
  PreviewCanvas(terrain, options).writePng(path);
}

}  // namespace gecco::terrain
