// `import kousen`: scenes loaded from files, dicts and strings, rendered into NumPy arrays by the
// same code as `kousen render` (bit for bit the CLI's image), and the tracer for batches of rays.
// docs/python.md describes the API.

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "kousen/accel/mesh_shape.h"
#include "kousen/image/compare.h"
#include "kousen/image/image_io.h"
#include "kousen/rays/ray_batch.h"
#include "kousen/render/denoise.h"
#include "kousen/render/film_layers.h"
#include "kousen/render/scene_render.h"
#include "kousen/scene/mesh_file.h"
#include "kousen/scene/scene_loader.h"
#include "kousen/util/error.h"
#include "kousen/util/names.h"
#include "kousen/util/parallel.h"

namespace py = pybind11;
using namespace kousen;

namespace {

// Warnings a scene's reader left, as Python warnings.
void warnAll(const std::vector<std::string>& warnings) {
  const py::object warn = py::module_::import("warnings").attr("warn");
  for (const std::string& w : warnings) warn(w);
}

// A value of **params or of a dict, as the JSON text an override (-D) reads.
std::string jsonText(const py::handle& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

std::shared_ptr<Scene> load(const std::string& path, const py::kwargs& params) {
  std::vector<Override> overrides;
  const bool mitsuba = sceneFormatOf(path, SceneFormat::kAuto) == SceneFormat::kMitsuba;
  for (const auto& [key, value] : params) {
    // A Mitsuba parameter takes its value as text, as in the XML; anything else is the JSON of
    // the Python value (a string stays a string: "true" is not true).
    const std::string name = key.cast<std::string>();
    const bool parameter = mitsuba && isParameterName(name) && py::isinstance<py::str>(value);
    overrides.push_back({name, parameter ? value.cast<std::string>() : jsonText(value)});
  }
  std::vector<std::string> warnings;
  auto scene = std::make_shared<Scene>();
  {
    py::gil_scoped_release release;
    *scene = loadScene(path, &warnings, {}, SceneFormat::kAuto, overrides);
  }
  warnAll(warnings);
  return scene;
}

std::shared_ptr<Scene> loadText(const std::string& text, const std::string& name,
                                const std::string& baseDir, SceneFormat format) {
  std::vector<std::string> warnings;
  auto scene = std::make_shared<Scene>();
  {
    py::gil_scoped_release release;
    *scene = loadSceneFromText(text, name, baseDir, &warnings, {}, format);
  }
  warnAll(warnings);
  return scene;
}

py::array_t<float> toArray(const Image& image) {
  py::array_t<float> array({image.height, image.width, 3});
  float* out = array.mutable_data();
  for (const Rgb& p : image.pixels) *out++ = p.r, *out++ = p.g, *out++ = p.b;
  return array;
}

// An (H, W, 3) float32 or float64 array as an image; ValueError for anything else, and for
// NaN or infinite values.
Image fromArray(const py::array& array, const char* what) {
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw py::value_error(
        fmt::format("{}: expected an array of shape (height, width, 3), got {} "
                    "dimensions",
                    what, array.ndim()));
  if (!py::isinstance<py::array_t<float>>(array) && !py::isinstance<py::array_t<double>>(array))
    throw py::value_error(fmt::format("{}: expected float32 or float64 values, got {}", what,
                                      py::str(array.dtype()).cast<std::string>()));
  if (array.shape(0) < 1 || array.shape(1) < 1 || array.shape(0) > kMaxImageSide ||
      array.shape(1) > kMaxImageSide)
    throw py::value_error(
        fmt::format("{}: {} x {} is no image size", what, array.shape(1), array.shape(0)));
  const auto values = py::array_t<float, py::array::c_style | py::array::forcecast>(array);
  Image image(int(array.shape(1)), int(array.shape(0)));
  const float* in = values.data();
  for (Rgb& p : image.pixels) {
    p = {in[0], in[1], in[2]};
    in += 3;
    if (!isFinite(p)) throw py::value_error(fmt::format("{}: NaN or infinite value", what));
  }
  return image;
}

// Shows progress as `kousen render` does on a terminal (a line rewritten in place), or as a
// line now and then elsewhere (a notebook's output cell).
class ProgressLine {
 public:
  explicit ProgressLine(uint64_t total) : total_(total), tty_(isatty(STDERR_FILENO)) {}
  void show(uint64_t done, bool last) {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (!last && !tty_ && std::chrono::duration<double>(now - shown_).count() < 5) return;
    shown_ = now;
    const double f = total_ ? double(done) / double(total_) : 1;
    const int bar = int(f * 30);
    const std::string eta =
        f > 0 && !last ? fmt::format(", {:.0f} s left", elapsed * (1 - f) / f) : "";
    py::print(fmt::format("{}[{}{}] {:5.1f}% {:.1f} s{}", tty_ ? "\r" : "", std::string(bar, '#'),
                          std::string(30 - bar, ' '), 100 * f, elapsed, eta),
              py::arg("end") = last || !tty_ ? "\n" : "", py::arg("flush") = true,
              py::arg("file") = py::module_::import("sys").attr("stderr"));
  }

 private:
  uint64_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), shown_{};
};

// The layers of a render as arrays by name: "colour" (height, width, 3), "albedo", "normal",
// "variance" (height, width, 3), "depth", "samples" (height, width).
py::dict layerArrays(const Image& colour, const Film& film, const std::vector<Layer>& layers) {
  const LayeredImage image = layeredImage(colour, film, layers, 0, 0, film.width, film.height);
  py::dict out;
  out["colour"] = toArray(colour);
  for (Layer layer : layers) {
    const std::string name(nameOf(layer));
    if (layer == Layer::kDepth || layer == Layer::kSamples) {
      py::array_t<float> a({film.height, film.width});
      const std::vector<float>& values =
          *image.find(layer == Layer::kDepth ? "depth.Z" : "samples");
      std::copy(values.begin(), values.end(), a.mutable_data());
      out[name.c_str()] = a;
    } else {
      out[name.c_str()] =
          toArray(image.rgb(name + ".", "<render>", layer == Layer::kNormal ? "XYZ" : "RGB"));
    }
  }
  return out;
}

py::object renderScene(const Scene& sceneIn, std::optional<int> spp, std::optional<int> threads,
                       std::optional<uint64_t> seed, std::optional<double> time,
                       std::optional<std::string> aovName, const py::object& progress,
                       std::optional<float> noiseThreshold, int minSpp, bool denoised,
                       const std::vector<std::string>& layerNames) {
  // The settings this call changes, on a copy of the settings only (the scene is shared).
  RenderSettings settings = sceneIn.settings;
  if (spp) {
    if (*spp < 1) throw py::value_error(fmt::format("spp must be at least 1, got {}", *spp));
    settings.spp = *spp;
  }
  if (seed) settings.seed = *seed;
  if (threads && (*threads < 0 || *threads > 4096))
    throw py::value_error(fmt::format("threads must be 0 to 4096, got {}", *threads));
  if (time && !(*time >= 0)) throw py::value_error("time must be a number of seconds >= 0");
  std::optional<Aov> aov;
  if (aovName) {
    aov = valueNamed<Aov>(*aovName);
    if (!aov) {
      const auto names = namesOf<Aov>();
      throw py::value_error(unknownNameMessage(Names<Aov>::kWhat, *aovName, names));
    }
  }
  std::vector<Layer> layers;
  for (const std::string& name : layerNames) {
    const auto layer = valueNamed<Layer>(name);
    if (!layer) {
      const auto names = namesOf<Layer>();
      throw py::value_error(unknownNameMessage(Names<Layer>::kWhat, name, names));
    }
    layers.push_back(*layer);
  }
  if (noiseThreshold && !(*noiseThreshold > 0 && *noiseThreshold <= 1))
    throw py::value_error("noise_threshold must be in (0, 1]");
  if (minSpp < 2) throw py::value_error(fmt::format("min_spp must be at least 2, got {}", minSpp));
  if (aov && (denoised || noiseThreshold || !layers.empty()))
    throw py::value_error("an AOV render takes no noise_threshold, denoise or layers");
  const Scene& scene = sceneIn;
  RenderJob job = jobFor(scene);
  job.noiseThreshold = noiseThreshold.value_or(0);
  job.minSpp = std::min(minSpp, settings.spp);
  job.layers = filmLayersFor(layers) | (noiseThreshold ? kStatistics : 0u) |
               (denoised ? kStatistics | kFeatures : 0u);
  job.spp = settings.spp;
  job.seed = settings.seed;
  if (time && *time > 0 && !spp) job.spp = Limits{}.spp;  // time alone: as many samples as fit
  job.threads = workerCount(threads.value_or(0));
  job.timeLimit = time.value_or(0);
  std::atomic<bool> cancel{false};
  job.cancel = &cancel;
  const Camera camera = scene.camera.make(job.width, job.height);
  const std::unique_ptr<Integrator> integrator = integratorFor(scene, aov);

  Film film(job.width, job.height, job.layers);
  RenderProgress counter;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::exception_ptr error;
  // The render runs on a thread of its own, without the GIL, while this one waits for it and
  // checks for Ctrl-C (Python's signal handlers run only here) and reports progress.
  std::thread worker([&] {
    try {
      render(camera, *integrator, job, film, &counter);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard lock(mutex);
    done = true;
    finished.notify_all();
  });
  const uint64_t total = uint64_t(job.width) * uint64_t(job.height) * uint64_t(job.spp);
  std::optional<ProgressLine> line;
  if (py::isinstance<py::bool_>(progress) && progress.cast<bool>()) line.emplace(total);
  const bool callback = !progress.is_none() && !py::isinstance<py::bool_>(progress);
  for (bool over = false; !over;) {
    {
      py::gil_scoped_release release;
      std::unique_lock lock(mutex);
      over = finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; });
    }
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (line) line->show(counter.samplesDone, over);
      if (callback) progress(counter.samplesDone.load(), total);
    } catch (...) {
      cancel = true;  // the tiles under way finish their sample: a second or less
      {
        py::gil_scoped_release release;
        worker.join();
      }
      throw;
    }
  }
  worker.join();
  if (error) std::rethrow_exception(error);
  Image colour;
  {
    py::gil_scoped_release release;
    colour = denoised ? denoise(denoiseInput(film, job.threads), {.threads = job.threads})
                      : film.resolve();
  }
  if (layers.empty()) return toArray(colour);
  return layerArrays(colour, film, layers);
}

struct Mesh {
  std::unique_ptr<MeshShape> shape;
};

// A batch of rays from (n, 3) arrays, checked: ValueError for shapes, dtypes, NaN or infinity.
std::vector<RayRecord> rayBatch(const py::array& origins, const py::array& directions, float tmin,
                                float tmax) {
  auto rays = [](const py::array& a, const char* what) {
    if (a.ndim() != 2 || a.shape(1) != 3)
      throw py::value_error(fmt::format("{}: expected an array of shape (n, 3)", what));
    if (!py::isinstance<py::array_t<float>>(a) && !py::isinstance<py::array_t<double>>(a))
      throw py::value_error(fmt::format("{}: expected float32 or float64 values", what));
    return py::array_t<float, py::array::c_style | py::array::forcecast>(a);
  };
  const auto o = rays(origins, "origins"), d = rays(directions, "directions");
  if (o.shape(0) != d.shape(0))
    throw py::value_error(
        fmt::format("origins has {} rays and directions {}", o.shape(0), d.shape(0)));
  if (std::isnan(tmin) || std::isnan(tmax) || tmin < 0 || tmax < tmin)
    throw py::value_error("expected 0 <= tmin <= tmax");
  const size_t n = size_t(o.shape(0));
  std::vector<RayRecord> batch(n);
  const float *po = o.data(), *pd = d.data();
  for (size_t i = 0; i < n; ++i) {
    batch[i] = {po[3 * i], po[3 * i + 1], po[3 * i + 2], tmin,
                pd[3 * i], pd[3 * i + 1], pd[3 * i + 2], tmax};
    for (float v :
         {po[3 * i], po[3 * i + 1], po[3 * i + 2], pd[3 * i], pd[3 * i + 1], pd[3 * i + 2]})
      if (!std::isfinite(v))
        throw py::value_error(fmt::format("ray {}: NaN or infinite origin or direction", i));
  }
  return batch;
}

int checkedThreads(int threads) {
  if (threads < 0 || threads > 4096)
    throw py::value_error(fmt::format("threads must be 0 to 4096, got {}", threads));
  return workerCount(threads);
}

// The answers as arrays: t (inf for a miss), primitive (-1 for a miss), part (which triangle of
// a mesh, else 0), u, v.
py::dict hitArrays(const std::vector<HitRecord>& hits, const std::vector<uint32_t>* parts) {
  const size_t n = hits.size();
  py::array_t<float> t(n), u(n), v(n);
  py::array_t<int64_t> prim(n), part(n);
  for (size_t i = 0; i < n; ++i) {
    const bool hit = hits[i].prim != kMissPrim;
    t.mutable_data()[i] = hit ? hits[i].t : std::numeric_limits<float>::infinity();
    prim.mutable_data()[i] = hit ? int64_t(hits[i].prim == kOccludedPrim ? 0 : hits[i].prim) : -1;
    part.mutable_data()[i] = hit && parts ? int64_t((*parts)[i]) : hit ? 0 : -1;
    u.mutable_data()[i] = hits[i].u, v.mutable_data()[i] = hits[i].v;
  }
  py::dict result;
  result["t"] = t, result["primitive"] = prim, result["part"] = part, result["u"] = u,
  result["v"] = v;
  return result;
}

py::dict traceMesh(const Mesh& mesh, const py::array& origins, const py::array& directions,
                   float tmin, float tmax, bool occluded, int threads) {
  const std::vector<RayRecord> batch = rayBatch(origins, directions, tmin, tmax);
  const int workers = checkedThreads(threads);
  std::vector<HitRecord> hits;
  {
    py::gil_scoped_release release;
    hits = traceBatch(*mesh.shape, batch, occluded, workers);
  }
  // A mesh's primitives are its triangles: the part is the primitive.
  return hitArrays(hits, nullptr);
}

// Through the whole scene (its aggregate, as the renderer traces): `primitive` numbers the
// scene's primitives in the aggregate's order (Scene.primitive_count of them), `part` the
// triangle of a mesh primitive. With tmin > 0 a ray starts at origin + tmin · direction.
py::dict traceScene(const Scene& scene, const py::array& origins, const py::array& directions,
                    float tmin, float tmax, bool occluded, int threads) {
  const std::vector<RayRecord> batch = rayBatch(origins, directions, tmin, tmax);
  const int workers = checkedThreads(threads);
  std::vector<HitRecord> hits(batch.size());
  std::vector<uint32_t> parts(batch.size());
  {
    py::gil_scoped_release release;
    std::unordered_map<const Primitive*, uint32_t> index;
    for (const Primitive* p : scene.aggregate->primitives())
      index.emplace(p, uint32_t(index.size()));
    parallelFor(batch.size(), 1024, workers, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const RayRecord& r = batch[i];
        const Vec3 d{r.dx, r.dy, r.dz};
        const Ray ray{Vec3{r.ox, r.oy, r.oz} + d * r.tmin, d, r.tmax - r.tmin};
        hits[i] = {0, kMissPrim, 0, 0};
        if (occluded) {
          if (scene.aggregate->occluded(ray)) hits[i] = {0, kOccludedPrim, 0, 0};
        } else if (const std::optional<Hit> h = scene.aggregate->intersect(ray)) {
          hits[i] = {h->shapeHit.t + r.tmin, index.at(h->primitive), h->shapeHit.u, h->shapeHit.v};
          parts[i] = h->shapeHit.index;
        }
      }
    });
  }
  return hitArrays(hits, &parts);
}

}  // namespace

PYBIND11_MODULE(kousen, m) {
  m.doc() = "Kousen, a CPU ray tracer: load scenes, render them into NumPy arrays (docs/python.md)";
  // Bad input files (scenes, meshes, images): the CLI's message, naming the file and the place.
  static py::exception<InputError> sceneError(m, "SceneError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(sceneError.ptr(), printable(e.what()).c_str());  // valid UTF-8
    }
  });

  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene")
      .def_property_readonly("width", [](const Scene& s) { return s.settings.width; })
      .def_property_readonly("height", [](const Scene& s) { return s.settings.height; })
      .def_property_readonly("spp", [](const Scene& s) { return s.settings.spp; })
      .def_property_readonly("primitive_count",
                             [](const Scene& s) { return s.aggregate->primitives().size(); })
      .def("render", &renderScene, py::arg("spp") = py::none(), py::arg("threads") = py::none(),
           py::arg("seed") = py::none(), py::arg("time") = py::none(), py::arg("aov") = py::none(),
           py::arg("progress") = false, py::arg("noise_threshold") = py::none(),
           py::arg("min_spp") = 16, py::arg("denoise") = false,
           py::arg("layers") = std::vector<std::string>{},
           "Render into a float32 array (height, width, 3) of linear values; with layers, a dict "
           "of arrays: colour and each layer");

  m.def("load", &load, py::arg("path"),
        "Load a Kousen JSON, pbrt-v4 or Mitsuba 3 scene (by extension); keyword arguments set "
        "scene values by their JSON path, or a Mitsuba scene's $parameters");
  m.def(
      "load_dict",
      [](const py::dict& d, const std::string& baseDir) {
        return loadText(jsonText(d), "<dict>", baseDir, SceneFormat::kKousen);
      },
      py::arg("scene"), py::arg("base_dir") = ".",
      "Load a scene given as a dict (the JSON format)");
  m.def(
      "load_string",
      [](const std::string& text, const std::string& format, const std::string& baseDir) {
        const SceneFormat f = format == "json"      ? SceneFormat::kKousen
                              : format == "pbrt"    ? SceneFormat::kPbrt
                              : format == "mitsuba" ? SceneFormat::kMitsuba
                                                    : SceneFormat::kAuto;
        if (f == SceneFormat::kAuto)
          throw py::value_error(fmt::format("format '{}': expected json, pbrt or mitsuba", format));
        return loadText(text, "<string>", baseDir, f);
      },
      py::arg("text"), py::arg("format") = "json", py::arg("base_dir") = ".",
      "Load a scene from text: Kousen JSON, pbrt-v4 or Mitsuba 3 XML");

  m.def(
      "write_image",
      [](const py::array& array, const std::string& path) {
        writeImage(fromArray(array, "write_image"), path);
      },
      py::arg("image"), py::arg("path"), "Write .png (sRGB), .exr or .pfm (linear)");
  m.def(
      "read_image", [](const std::string& path) { return toArray(readImage(path)); },
      py::arg("path"));
  m.def(
      "read_layers",
      [](const std::string& path) {
        const LayeredImage image = readLayeredExr(path);
        py::dict out;
        for (const auto& [name, values] : image.channels) {
          py::array_t<float> a({image.height, image.width});
          std::copy(values.begin(), values.end(), a.mutable_data());
          out[name.c_str()] = a;
        }
        return out;
      },
      py::arg("path"), "Every channel of an EXR file by name, as float32 arrays (height, width)");
  m.def(
      "compare",
      [](const py::array& a, const py::array& b) {
        const Image x = fromArray(a, "compare"), y = fromArray(b, "compare");
        if (x.width != y.width || x.height != y.height)
          throw py::value_error("compare: the images differ in size");
        const ImageDifference d = compareImages(x, y);
        py::dict r;
        r["rmse"] = d.rmse, r["max_difference"] = d.maxAbs,
        r["differing_pixels"] = d.differingPixels;
        return r;
      },
      py::arg("image"), py::arg("reference"), "RMSE and largest difference, as kousen compare");

  py::class_<Mesh>(m, "Mesh");
  m.def(
      "load_mesh",
      [](const std::string& path) {
        Mesh mesh;
        py::gil_scoped_release release;
        mesh.shape = std::make_unique<MeshShape>(readMeshFile(path).mesh);
        return mesh;
      },
      py::arg("path"), "A mesh (.obj, .ply, .gltf, .glb) with its tree, for trace()");
  // One function, two overloads: through a mesh (load_mesh) or through a whole scene.
  const char* traceDoc =
      "Closest hits (or, occluded=True, any hit) of rays through a mesh or a whole scene: a dict "
      "of arrays t (inf: missed), primitive (-1: missed), part, u, v";
  m.def("trace", &traceMesh, py::arg("mesh"), py::arg("origins"), py::arg("directions"),
        py::arg("tmin") = 0.0f, py::arg("tmax") = std::numeric_limits<float>::infinity(),
        py::arg("occluded") = false, py::arg("threads") = 0, traceDoc);
  m.def("trace", &traceScene, py::arg("scene"), py::arg("origins"), py::arg("directions"),
        py::arg("tmin") = 0.0f, py::arg("tmax") = std::numeric_limits<float>::infinity(),
        py::arg("occluded") = false, py::arg("threads") = 0, traceDoc);
}
