// The Python module `asvnav` (pybind11; docs/library.md, "Python"): the simulator, the STIM300
// and NMEA decoders, the INS and the EKF stepwise, the Allan deviation, the whiteness tests and
// the Monte Carlo study, with numpy arrays in and out. One translation unit, built on
// pybind11's core and numpy and stl headers (no pybind11/eigen.h): the arrays
// are copied element by element, which keeps the module's compile time small.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "asvnav/analysis/allan.h"
#include "asvnav/analysis/whiteness.h"
#include "asvnav/core/error.h"
#include "asvnav/core/fix_quality.h"
#include "asvnav/core/rotation.h"
#include "asvnav/core/time.h"
#include "asvnav/eval/mc_run.h"
#include "asvnav/eval/montecarlo.h"
#include "asvnav/eval/study.h"
#include "asvnav/filter/ekf_bank.h"
#include "asvnav/filter/ins.h"
#include "asvnav/io/filter_config.h"
#include "asvnav/io/montecarlo_config.h"
#include "asvnav/io/montecarlo_output.h"
#include "asvnav/io/montecarlo_setup.h"
#include "asvnav/io/nmea_json.h"
#include "asvnav/io/pipeline_config.h"
#include "asvnav/io/recording.h"
#include "asvnav/io/scenario_config.h"
#include "asvnav/io/sensor_config.h"
#include "asvnav/io/simulation_recording.h"
#include "asvnav/io/truth_csv.h"
#include "asvnav/io/vessel_config.h"
#include "asvnav/io/yaml_reader.h"
#include "asvnav/nav/pipeline.h"
#include "asvnav/nav/solution.h"
#include "asvnav/protocol/nmea.h"
#include "asvnav/protocol/stim300_framer.h"
#include "asvnav/sim/sensor_emulator.h"
#include "asvnav/sim/truth.h"

namespace py = pybind11;
using namespace asvnav;
// File arguments: str or os.PathLike.
using Path = std::filesystem::path;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---- numpy helpers ----

py::array_t<double> matrix_array(const double* col_major, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> a({rows, cols});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t j = 0; j < cols; ++j)
      r(i, j) = col_major[j * rows + i];
  return a;
}

template <class Derived> py::array_t<double> to_array(const Eigen::MatrixBase<Derived>& m) {
  const Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> c = m;
  if (Derived::ColsAtCompileTime == 1) {
    py::array_t<double> a(static_cast<py::ssize_t>(c.rows()));
    std::copy(c.data(), c.data() + c.size(), a.mutable_data());
    return a;
  }
  return matrix_array(c.data(), c.rows(), c.cols());
}

py::array_t<double> vector_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A 1-D array of doubles (anything numpy converts); throws ValueError otherwise.
std::vector<double> as_vector(const Array& a, const char* what) {
  if (a.ndim() != 1)
    throw py::value_error(std::string(what) + ": expected a 1-D array, got " +
                          std::to_string(a.ndim()) + " dimensions");
  return {a.data(), a.data() + a.size()};
}

Vector3d as_vec3(const Array& a, const char* what) {
  if (a.ndim() != 1 || a.size() != 3)
    throw py::value_error(std::string(what) + ": expected 3 values");
  return {a.data()[0], a.data()[1], a.data()[2]};
}

// An N x 3 array of a sample field.
template <class T, class Get> py::array_t<double> rows3(const std::vector<T>& v, Get get) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector3d& x = get(v[i]);
    for (int j = 0; j < 3; ++j)
      r(static_cast<py::ssize_t>(i), j) = x(j);
  }
  return a;
}

template <class U, class T, class Get> py::array_t<U> column(const std::vector<T>& v, Get get) {
  py::array_t<U> a(static_cast<py::ssize_t>(v.size()));
  U* d = a.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i)
    d[i] = static_cast<U>(get(v[i]));
  return a;
}

std::span<const std::uint8_t> byte_span(const py::bytes& b) {
  char* p = nullptr;
  Py_ssize_t n = 0;
  PyBytes_AsStringAndSize(b.ptr(), &p, &n);
  return {reinterpret_cast<const std::uint8_t*>(p), static_cast<std::size_t>(n)};
}

py::object json_to_python(const io::Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// ---- configuration files (as the CLI reads them) ----

vessel::VesselParams vessel_from(const std::optional<Path>& path) {
  return path ? io::load_vessel_file(path->string()) : vessel::falcon360t_defaults();
}

// The estimator options: the sensor files' noise (filter_defaults_from_sensors), then the
// filter file's keys over them (apps/asvnav/filter_support.cpp).
io::FilterConfig filter_config_from(const std::optional<Path>& config,
                                    const std::optional<Path>& stim300,
                                    const std::optional<Path>& gnss) {
  const io::Stim300Config s =
      stim300 ? io::load_stim300_config(stim300->string()) : io::default_stim300_config();
  const io::GnssConfig g = gnss ? io::load_gnss_config(gnss->string()) : io::default_gnss_config();
  io::FilterConfig fc = io::filter_defaults_from_sensors(s, g);
  if (config)
    fc = io::load_filter_config(config->string(), fc);
  return fc;
}

// ---- 1. the simulator ----

// A scenario file, or a dict in the scenario file's schema (written as JSON, which YAML reads,
// so the loader checks it as strictly as a file; numpy arrays become lists).
sim::Scenario scenario_from(const py::object& scenario, std::string& source) {
  if (py::isinstance<py::dict>(scenario)) {
    const py::object to_list = py::cpp_function([](const py::object& o) {
      if (py::hasattr(o, "tolist"))
        return o.attr("tolist")();
      throw py::type_error("scenario: a value of type " +
                           py::str(py::type::handle_of(o).attr("__name__")).cast<std::string>() +
                           " is not a number, string, list or dict");
    });
    const std::string text = py::module_::import("json")
                                 .attr("dumps")(scenario, py::arg("default") = to_list)
                                 .cast<std::string>();
    source = "(scenario dict)";
    io::YamlMap m = io::YamlMap::load_string(text, source);
    return io::read_scenario(m);
  }
  source = scenario.cast<Path>().string();
  return io::load_scenario_file(source);
}

// One emulated device's bytes as received: all of them, and the receive time and first byte of
// each chunk (the form decode_stim300 and decode_nmea take).
struct RawStream {
  std::string data;
  std::vector<std::int64_t> t_ns, offset;
};

py::dict raw_stream_dict(const RawStream& r) {
  py::dict d;
  d["data"] = py::bytes(r.data);
  py::array_t<std::int64_t> t(static_cast<py::ssize_t>(r.t_ns.size())),
      o(static_cast<py::ssize_t>(r.offset.size()));
  std::copy(r.t_ns.begin(), r.t_ns.end(), t.mutable_data());
  std::copy(r.offset.begin(), r.offset.end(), o.mutable_data());
  d["chunk_t_ns"] = t;
  d["chunk_offset"] = o;
  return d;
}

py::dict simulate(const py::object& scenario, const std::optional<Path>& vessel,
                  std::optional<std::uint64_t> seed, double output_rate_hz, bool raw,
                  const std::optional<Path>& stim300, const std::optional<Path>& gnss,
                  const std::optional<Path>& recording) {
  const vessel::VesselParams p = vessel_from(vessel);
  std::string source;
  sim::Scenario sc = scenario_from(scenario, source);
  if (seed)
    sc.seed = *seed;
  const bool emulate = raw || recording;
  std::vector<sim::TruthSample> tr;
  RawStream streams[3];
  {
    py::gil_scoped_release release;
    std::unique_ptr<sim::SensorEmulator> emu;
    std::unique_ptr<io::RecordingWriter> rec;
    if (emulate) {
      const io::Stim300Config s =
          stim300 ? io::load_stim300_config(stim300->string()) : io::default_stim300_config();
      const io::GnssConfig g =
          gnss ? io::load_gnss_config(gnss->string()) : io::default_gnss_config();
      const sim::SensorEmulatorOptions eo = io::simulation_emulator_options(s, g, sc);
      if (recording) {
        io::SimulationSources src;
        src.scenario_file = source;
        src.stim300_file = stim300 ? stim300->string() : "";
        src.gnss_file = gnss ? gnss->string() : "";
        src.truth_file = "truth.csv";
        src.truth_rate_hz = output_rate_hz;
        src.software_version = ASVNAV_VERSION;
        rec = std::make_unique<io::RecordingWriter>(recording->string(),
                                                    io::simulation_manifest(sc, eo, src));
      }
      emu = std::make_unique<sim::SensorEmulator>(
          eo, sc.seed, [&](sim::RawDevice d, TimeNs t, std::span<const std::uint8_t> b) {
            RawStream& r = streams[static_cast<std::size_t>(d)];
            r.t_ns.push_back(t);
            r.offset.push_back(static_cast<std::int64_t>(r.data.size()));
            r.data.append(reinterpret_cast<const char*>(b.data()), b.size());
            if (rec)
              rec->write(static_cast<std::size_t>(d), t, b);
          });
    }
    tr = sim::simulate(p, sc, sc.seed, output_rate_hz,
                       emu ? std::function<void(const sim::TruthSample&)>(
                                 [&emu](const sim::TruthSample& t) { emu->on_truth(t); })
                           : std::function<void(const sim::TruthSample&)>());
    if (rec) {
      rec->close();
      io::TruthCsvWriter csv(recording->string() + "/truth.csv");
      for (const sim::TruthSample& t : tr)
        csv.write(t);
      csv.close();
    }
  }
  const auto n = static_cast<py::ssize_t>(tr.size());
  py::array_t<double> eta({n, py::ssize_t{6}}), nu({n, py::ssize_t{6}}),
      nu_dot({n, py::ssize_t{6}});
  auto e = eta.mutable_unchecked<2>();
  auto v = nu.mutable_unchecked<2>();
  auto a = nu_dot.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int j = 0; j < 6; ++j) {
      const auto& s = tr[static_cast<std::size_t>(i)];
      e(i, j) = s.eta(j);
      v(i, j) = s.nu(j);
      a(i, j) = s.nu_dot(j);
    }
  py::dict d;
  d["t_ns"] = column<std::int64_t>(tr, [](const sim::TruthSample& s) { return s.t_ns; });
  d["t"] = column<double>(tr, [](const sim::TruthSample& s) { return ns_to_s(s.t_ns); });
  d["eta"] = eta;
  d["nu"] = nu;
  d["nu_dot"] = nu_dot;
  d["thrust_N"] = column<double>(tr, [](const sim::TruthSample& s) { return s.u.f_N; });
  d["thruster_angle_rad"] =
      column<double>(tr, [](const sim::TruthSample& s) { return s.u.alpha_rad; });
  d["throttle_lever_rad"] =
      column<double>(tr, [](const sim::TruthSample& s) { return s.lever_rad; });
  d["scenario"] = sc.name;
  d["seed"] = sc.seed;
  if (emulate) {
    py::dict r;
    r["stim300"] = raw_stream_dict(streams[0]);
    r["gnss"] = raw_stream_dict(streams[1]);
    r["encoders"] = raw_stream_dict(streams[2]);
    d["raw"] = r;
  }
  return d;
}

// ---- 2. the decoders ----

protocol::Stim300Config stim300_config(int datagram, const std::string& gyro, int acc_range) {
  protocol::Stim300Config c;
  if (datagram < 0 || datagram > 0xFF || !protocol::stim300_layout(std::uint8_t(datagram)))
    throw UsageError("datagram: unsupported identifier " + std::to_string(datagram) +
                     " (0x90-0x94, 0xA5-0xA7)");
  c.datagram = static_cast<protocol::Stim300Datagram>(datagram);
  if (gyro == "rate")
    c.gyro_output = protocol::Stim300GyroOutput::AngularRate;
  else if (gyro == "angle")
    c.gyro_output = protocol::Stim300GyroOutput::IncrementalAngle;
  else
    throw UsageError("gyro must be 'rate' or 'angle', not '" + gyro + "'");
  switch (acc_range) {
  case 5:
  case 10:
  case 30:
  case 80:
    c.acc_range = static_cast<protocol::Stim300AccRange>(acc_range);
    break;
  default:
    throw UsageError("acc_range must be 5, 10, 30 or 80 (g)");
  }
  return c;
}

// The chunks of `data` as received: chunk i starts at byte chunk_offset[i] and was received at
// chunk_t_ns[i] (simulate(raw=True) gives both); without them, one chunk received at t = 0.
// Calls feed(span, t_ns) per chunk; ValueError for offsets that do not partition the data.
using Int64Array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
template <class Feed>
void for_each_chunk(const py::bytes& data, const std::optional<Int64Array>& chunk_t_ns,
                    const std::optional<Int64Array>& chunk_offset, Feed&& feed) {
  const std::span<const std::uint8_t> all = byte_span(data);
  if (!chunk_t_ns && !chunk_offset) {
    feed(all, TimeNs{0});
    return;
  }
  if (!chunk_t_ns || !chunk_offset)
    throw py::value_error("chunk_t_ns and chunk_offset go together");
  if (chunk_t_ns->ndim() != 1 || chunk_offset->ndim() != 1 ||
      chunk_t_ns->size() != chunk_offset->size())
    throw py::value_error("chunk_t_ns and chunk_offset: expected two 1-D arrays of one length");
  const std::int64_t* t = chunk_t_ns->data();
  const std::int64_t* o = chunk_offset->data();
  const auto n = static_cast<std::size_t>(chunk_offset->size());
  const auto size = static_cast<std::int64_t>(all.size());
  if (n == 0 ? size != 0 : o[0] != 0)
    throw py::value_error("chunk_offset: the first chunk must start at byte 0");
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t end = i + 1 < n ? o[i + 1] : size;
    if (end < o[i] || end > size)
      throw py::value_error("chunk_offset[" + std::to_string(i) + "] = " + std::to_string(o[i]) +
                            ": offsets must increase within the " + std::to_string(size) +
                            " bytes");
    feed(all.subspan(static_cast<std::size_t>(o[i]), static_cast<std::size_t>(end - o[i])),
         TimeNs{t[i]});
  }
}

py::dict decode_stim300(const py::bytes& data, int datagram, const std::string& gyro, int acc_range,
                        const std::optional<Int64Array>& chunk_t_ns,
                        const std::optional<Int64Array>& chunk_offset) {
  protocol::Stim300Framer framer(stim300_config(datagram, gyro, acc_range));
  std::vector<protocol::Stim300Sample> s;
  for_each_chunk(data, chunk_t_ns, chunk_offset,
                 [&](std::span<const std::uint8_t> c, TimeNs t) { framer.feed(c, t, s); });
  framer.flush(s);
  using S = protocol::Stim300Sample;
  py::dict d;
  d["t_ns"] = column<std::int64_t>(s, [](const S& x) { return x.t_ns; });
  d["counter"] = column<std::uint8_t>(s, [](const S& x) { return x.counter; });
  d["latency_us"] = column<std::uint16_t>(s, [](const S& x) { return x.latency_us; });
  d["valid"] = column<bool>(s, [](const S& x) { return x.valid; });
  d["gyro"] = rows3(s, [](const S& x) -> const Eigen::Vector3d& { return x.gyro; });
  d["status_gyro"] = column<std::uint8_t>(s, [](const S& x) { return x.status_gyro.raw; });
  const auto layout = *protocol::stim300_layout(std::uint8_t(datagram));
  if (layout.has_acc) {
    d["acc"] = rows3(s, [](const S& x) -> const Eigen::Vector3d& { return x.acc; });
    d["status_acc"] = column<std::uint8_t>(s, [](const S& x) { return x.status_acc.raw; });
  }
  if (layout.has_incl) {
    d["incl"] = rows3(s, [](const S& x) -> const Eigen::Vector3d& { return x.incl; });
    d["status_incl"] = column<std::uint8_t>(s, [](const S& x) { return x.status_incl.raw; });
  }
  if (layout.has_temp) {
    d["temp_gyro"] = rows3(s, [](const S& x) -> const Eigen::Vector3d& { return x.temp_gyro; });
    if (layout.has_acc)
      d["temp_acc"] = rows3(s, [](const S& x) -> const Eigen::Vector3d& { return x.temp_acc; });
    if (layout.has_incl)
      d["temp_incl"] = rows3(s, [](const S& x) -> const Eigen::Vector3d& { return x.temp_incl; });
  }
  const auto& st = framer.stats();
  py::dict stats;
  stats["bytes_in"] = st.bytes_in;
  stats["frames_accepted"] = st.frames_accepted;
  stats["bytes_accepted"] = st.bytes_accepted;
  stats["flagged_samples"] = st.flagged_samples;
  stats["crc_failures"] = st.crc_failures;
  stats["bytes_skipped"] = st.bytes_skipped;
  stats["sync_losses"] = st.sync_losses;
  stats["counter_gaps"] = st.counter_gaps;
  stats["samples_lost"] = st.samples_lost;
  d["stats"] = stats;
  return d;
}

py::object opt(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

// A JSON value as the Python object json.loads would make of it (dict keys in their order).
py::object to_python(const io::Json& j) {
  using T = io::Json::value_t;
  switch (j.type()) {
  case T::null:
    return py::none();
  case T::boolean:
    return py::bool_(j.get<bool>());
  case T::number_integer:
    return py::int_(j.get<std::int64_t>());
  case T::number_unsigned:
    return py::int_(j.get<std::uint64_t>());
  case T::number_float:
    return py::float_(j.get<double>());
  case T::string:
    return py::str(j.get<std::string>());
  case T::array: {
    py::list l;
    for (const auto& e : j)
      l.append(to_python(e));
    return l;
  }
  case T::object: {
    py::dict d;
    for (const auto& [k, v] : j.items())
      d[py::str(k)] = to_python(v);
    return d;
  }
  default:
    throw std::logic_error("to_python: a JSON value of no Python type");
  }
}

// One sentence as a dict with the keys of `asvnav decode nmea --json` (io/nmea_json.h).
py::dict nmea_dict(const protocol::NmeaSentence& s) {
  return py::dict(to_python(io::nmea_json(s)));
}

const char* nmea_error_name(protocol::NmeaError e) {
  switch (e) {
  case protocol::NmeaError::Ok:
    return "ok";
  case protocol::NmeaError::Overlong:
    return "overlong";
  case protocol::NmeaError::NotSentence:
    return "not_sentence";
  case protocol::NmeaError::MissingChecksum:
    return "missing_checksum";
  case protocol::NmeaError::BadChecksum:
    return "bad_checksum";
  case protocol::NmeaError::Unknown:
    return "unknown";
  case protocol::NmeaError::Malformed:
    return "malformed";
  }
  return "unknown";
}

py::dict decode_nmea(const py::bytes& data, std::size_t max_line,
                     const std::optional<Int64Array>& chunk_t_ns,
                     const std::optional<Int64Array>& chunk_offset) {
  protocol::NmeaOptions o;
  o.max_line_length = max_line;
  protocol::NmeaDecoder dec(o);
  py::list records;
  std::vector<std::int64_t> times;
  auto sink = [&](const protocol::NmeaRecord& r) {
    records.append(nmea_dict(r.sentence));
    times.push_back(r.t_ns);
  };
  for_each_chunk(data, chunk_t_ns, chunk_offset,
                 [&](std::span<const std::uint8_t> c, TimeNs t) { dec.feed(c, t, sink); });
  dec.flush(sink);
  const auto& st = dec.stats();
  py::dict stats;
  stats["bytes_in"] = st.bytes_in;
  stats["lines"] = st.lines;
  stats["accepted"] = st.accepted;
  stats["overlong"] = st.overlong;
  stats["not_sentence"] = st.not_sentence;
  stats["missing_checksum"] = st.missing_checksum;
  stats["bad_checksum"] = st.bad_checksum;
  stats["unknown"] = st.unknown;
  stats["malformed"] = st.malformed;
  py::dict d;
  d["records"] = records;
  py::array_t<std::int64_t> t(static_cast<py::ssize_t>(times.size()));
  std::copy(times.begin(), times.end(), t.mutable_data());
  d["t_ns"] = t;
  d["stats"] = stats;
  return d;
}

// One line -> its dict; ValueError naming the reason when it is not accepted.
py::dict parse_nmea_line(const std::string& line, std::size_t max_line) {
  protocol::NmeaOptions o;
  o.max_line_length = max_line;
  protocol::NmeaSentence s;
  const protocol::NmeaError e = protocol::parse_nmea(line, s, o);
  if (e != protocol::NmeaError::Ok)
    throw py::value_error(std::string("parse_nmea: ") + nmea_error_name(e) + ": '" + line + "'");
  return nmea_dict(s);
}

// ---- 3. the estimators ----

const char* status_name(filter::Status s) {
  switch (s) {
  case filter::Status::kApplied:
    return "applied";
  case filter::Status::kPending:
    return "pending";
  case filter::Status::kAppliedLate:
    return "applied_late";
  case filter::Status::kNotInitialised:
    return "not_initialised";
  case filter::Status::kRejectedInvalid:
    return "rejected_invalid";
  case filter::Status::kRejectedTime:
    return "rejected_time";
  case filter::Status::kRejectedGate:
    return "rejected_gate";
  case filter::Status::kRejectedTooLate:
    return "rejected_too_late";
  case filter::Status::kIgnored:
    return "ignored";
  }
  return "unknown";
}

const char* mode_name(filter::Mode m) {
  switch (m) {
  case filter::Mode::kUninitialised:
    return "uninitialised";
  case filter::Mode::kAided:
    return "aided";
  case filter::Mode::kDeadReckoning:
    return "dead_reckoning";
  case filter::Mode::kInitialising:
    return "initialising";
  }
  return "unknown";
}

py::dict estimate_dict(const filter::Estimate& e) {
  py::dict d;
  d["t_ns"] = e.t_ns;
  d["mode"] = mode_name(e.mode);
  d["x"] = to_array(e.x);
  d["sigma"] = to_array(e.sigma);
  d["eta"] = to_array(e.x.segment<6>(filter::StateID::kPos));
  d["nu"] = to_array(e.x.segment<6>(filter::StateID::kVel));
  d["P_pos"] = to_array(e.P_pos);
  d["P_att"] = to_array(e.P_att);
  d["P_vel"] = to_array(e.P_vel);
  d["P_pos_att"] = to_array(e.P_pos_att);
  d["time_since_fix_s"] = e.time_since_fix_s;
  d["nis_imu"] = e.nis_imu;
  d["nis_inclinometer"] = e.nis_inclinometer;
  d["nis_gnss_position"] = e.nis_gnss_position;
  d["nis_gnss_heading"] = e.nis_gnss_heading;
  d["nis_gnss_velocity"] = e.nis_gnss_velocity;
  return d;
}

py::dict channel_dict(const filter::ChannelCounters& c) {
  py::dict d;
  d["received"] = c.received;
  d["applied"] = c.applied;
  d["applied_late"] = c.applied_late;
  d["rejected_invalid"] = c.rejected_invalid;
  d["rejected_time"] = c.rejected_time;
  d["rejected_gate"] = c.rejected_gate;
  d["rejected_too_late"] = c.rejected_too_late;
  d["reacquisitions"] = c.reacquisitions;
  return d;
}

py::dict counters_dict(const filter::Counters& c) {
  py::dict d;
  d["imu"] = channel_dict(c.imu);
  d["inclinometer"] = channel_dict(c.inclinometer);
  d["gnss_position"] = channel_dict(c.gnss_position);
  d["gnss_heading"] = channel_dict(c.gnss_heading);
  d["gnss_velocity"] = channel_dict(c.gnss_velocity);
  d["thruster"] = channel_dict(c.thruster);
  d["vessel_model"] = channel_dict(c.vessel_model);
  d["gnss_no_fix"] = c.gnss_no_fix;
  d["outages"] = c.outages;
  d["outage_time_s"] = c.outage_time_s;
  d["predict_steps"] = c.predict_steps;
  d["imu_gaps"] = c.imu_gaps;
  d["replays"] = c.replays;
  d["replayed_epochs"] = c.replayed_epochs;
  d["covariance_repairs"] = c.covariance_repairs;
  d["restarts"] = c.restarts;
  return d;
}

filter::GnssMeasurement gnss_measurement(std::int64_t t_ns, const std::string& quality,
                                         const std::optional<Array>& p_n,
                                         std::optional<double> heading_rad,
                                         const std::optional<Array>& v_n, double sigma_north_m,
                                         double sigma_east_m, double sigma_down_m,
                                         double sigma_heading_rad, double sigma_velocity_m_s) {
  filter::GnssMeasurement m;
  m.t_ns = t_ns;
  const auto q = fix_quality_from_name(quality);
  if (!q)
    throw UsageError("quality must be none, autonomous, dgps, rtk_float or rtk_fixed, not '" +
                     quality + "'");
  m.quality = *q;
  if (p_n) {
    m.has_position = true;
    m.p_n_m = as_vec3(*p_n, "p_n");
  }
  if (heading_rad) {
    m.has_heading = true;
    m.heading_rad = *heading_rad;
  }
  if (v_n) {
    if (v_n->ndim() != 1 || v_n->size() != 2)
      throw py::value_error("v_n: expected 2 values (north, east)");
    m.has_velocity = true;
    m.v_n_m_s = Vector2d(v_n->data()[0], v_n->data()[1]);
  }
  m.sigma_north_m = sigma_north_m;
  m.sigma_east_m = sigma_east_m;
  m.sigma_down_m = sigma_down_m;
  m.sigma_heading_rad = sigma_heading_rad;
  m.sigma_velocity_m_s = sigma_velocity_m_s;
  return m;
}

// The INS and the EKF, each owning its estimator.
struct PyIns {
  filter::Ins f;
  PyIns(const io::FilterConfig& fc, const vessel::VesselParams& v) : f(fc.ekf, fc.ins, v) {}
};
struct PyEkf {
  filter::EkfBank f;
  PyEkf(const io::FilterConfig& fc, const vessel::VesselParams& v) : f(v, fc.ekf) {}
};

constexpr const char* kGnssDoc =
    "One GNSS epoch: quality (none, autonomous, dgps, rtk_float, rtk_fixed), antenna position "
    "p_n in the local NED frame [m], dual-antenna heading [rad], horizontal velocity v_n "
    "(north, east) [m/s], each optional; receiver sigmas (NaN: the configured table). Returns "
    "the status.";

// process_imu, process_inclinometer, process_gnss, process_thruster, estimate, counters,
// initialised, time_ns, mode: the methods the two estimators share.
template <class W> void bind_estimator(py::class_<W>& c) {
  c.def(py::init([](const std::optional<Path>& config, const std::optional<Path>& stim300,
                    const std::optional<Path>& gnss, const std::optional<Path>& vessel) {
          return new W(filter_config_from(config, stim300, gnss), vessel_from(vessel));
        }),
        py::arg("config") = py::none(), py::arg("stim300") = py::none(),
        py::arg("gnss") = py::none(), py::arg("vessel") = py::none(),
        "Options from a filter YAML (asvnav filter --config) over those the sensor files give "
        "(built-in STIM300 and MB-Two defaults unless given); the vessel file for the model "
        "(default: the built-in Falcon 360T).")
      .def(
          "process_imu",
          [](W& w, std::int64_t t_ns, const Array& gyro, const Array& accel) {
            filter::ImuMeasurement m;
            m.t_ns = t_ns;
            m.gyro_rad_s = as_vec3(gyro, "gyro");
            m.accel_m_s2 = as_vec3(accel, "accel");
            return status_name(w.f.process(m));
          },
          py::arg("t_ns"), py::arg("gyro"), py::arg("accel"),
          "One 200 Hz IMU sample: angular rate [rad/s] and specific force [m/s^2] in {b}. "
          "Returns the status.")
      .def(
          "process_inclinometer",
          [](W& w, std::int64_t t_ns, double roll_rad, double pitch_rad) {
            return status_name(
                w.f.process(filter::InclinometerMeasurement{t_ns, roll_rad, pitch_rad}));
          },
          py::arg("t_ns"), py::arg("roll_rad"), py::arg("pitch_rad"))
      .def(
          "process_gnss",
          [](W& w, std::int64_t t_ns, const std::string& quality, const std::optional<Array>& p_n,
             std::optional<double> heading_rad, const std::optional<Array>& v_n, double sn,
             double se, double sd, double sh, double sv) {
            return status_name(w.f.process(
                gnss_measurement(t_ns, quality, p_n, heading_rad, v_n, sn, se, sd, sh, sv)));
          },
          py::arg("t_ns"), py::arg("quality") = "rtk_fixed", py::arg("p_n") = py::none(),
          py::arg("heading_rad") = py::none(), py::arg("v_n") = py::none(),
          py::arg("sigma_north_m") = kNaN, py::arg("sigma_east_m") = kNaN,
          py::arg("sigma_down_m") = kNaN, py::arg("sigma_heading_rad") = kNaN,
          py::arg("sigma_velocity_m_s") = kNaN, kGnssDoc)
      .def(
          "process_thruster",
          [](W& w, std::int64_t t_ns, double f_N, double alpha_rad) {
            return status_name(w.f.process(filter::ThrusterMeasurement{t_ns, f_N, alpha_rad}));
          },
          py::arg("t_ns"), py::arg("f_N"), py::arg("alpha_rad"))
      .def(
          "estimate", [](const W& w) { return estimate_dict(w.f.estimate()); },
          "The estimate in the EKF's parametrisation (x, sigma: 37 states in StateID order; eta, "
          "nu; the NEES blocks; the NIS of this epoch).")
      .def("counters", [](const W& w) { return counters_dict(w.f.counters()); })
      .def_property_readonly("initialised", [](const W& w) { return w.f.initialised(); })
      .def_property_readonly("time_ns", [](const W& w) { return w.f.time_ns(); })
      .def_property_readonly("mode", [](const W& w) { return mode_name(w.f.mode()); })
      .def_property_readonly("name", [](const W& w) { return std::string(w.f.name()); });
}

py::dict ins_state_dict(const filter::InsState& x) {
  py::dict d;
  d["p_n"] = to_array(x.p_n);
  d["v_n"] = to_array(x.v_n);
  d["q_nb"] = to_array(Eigen::Vector4d(x.q_nb.w(), x.q_nb.x(), x.q_nb.y(), x.q_nb.z()));
  d["R_nb"] = to_array(x.R_nb());
  d["b_g"] = to_array(x.b_g);
  d["b_a"] = to_array(x.b_a);
  d["c_n"] = to_array(x.c_n);
  d["nu_m"] = to_array(x.nu_m);
  d["a_m"] = to_array(x.a_m);
  d["k_g"] = to_array(x.k_g);
  d["m_g"] = to_array(x.m_g);
  d["e_g"] = to_array(x.e_g);
  return d;
}

// The measurements the pipeline hands the estimators (nav/pipeline.cpp's conversions of the
// drivers' samples), decoded from a recording by nav::PipelineDecoder with the drivers' options
// of the sensor files: per IMU epoch the 200 Hz IMU sample and its inclinometer sample (NaN
// when the block had no valid sample), the GNSS epochs (NaN for an absent part) and the
// thruster inputs, and `order`, the kind of each event in arrival order (0 IMU and
// inclinometer, 1 GNSS, 2 thruster), the order in which the pipeline processes them.
// The configuration files of a pipeline run, as asvnav filter takes them (absent: defaults).
io::PipelineFiles pipeline_files(const std::optional<Path>& config,
                                 const std::optional<Path>& vessel,
                                 const std::optional<Path>& stim300,
                                 const std::optional<Path>& gnss) {
  io::PipelineFiles f;
  f.config = config ? config->string() : "";
  f.vessel = vessel ? vessel->string() : "";
  f.stim300 = stim300 ? stim300->string() : "";
  f.gnss = gnss ? gnss->string() : "";
  return f;
}

py::dict recording_measurements(const Path& recording, const std::optional<Path>& stim300,
                                const std::optional<Path>& gnss,
                                const std::optional<Path>& vessel) {
  io::FilterConfig fc;
  const nav::PipelineOptions po =
      io::pipeline_options(pipeline_files(std::nullopt, vessel, stim300, gnss), "ins", fc);
  io::RecordingReader rec(recording.string());
  nav::PipelineDecoder dec(po);
  std::vector<nav::PipelineEvent> ev;
  io::RecordingSource source(rec);
  nav::DeviceChunk c;
  while (source(c))
    dec.feed(c.device, c.bytes, c.t_ns, ev);
  dec.finish(ev);

  std::vector<filter::ImuMeasurement> imu;
  std::vector<filter::InclinometerMeasurement> incl;
  std::vector<filter::GnssMeasurement> fixes;
  std::vector<filter::ThrusterMeasurement> thr;
  py::array_t<std::uint8_t> order(static_cast<py::ssize_t>(ev.size()));
  std::uint8_t* kind = order.mutable_data();
  for (const nav::PipelineEvent& e : ev) {
    if (const auto* i = std::get_if<nav::ImuEvent>(&e)) {
      *kind++ = 0;
      filter::ImuMeasurement m;
      m.t_ns = i->imu.t_ns;
      m.gyro_rad_s = i->imu.valid() ? i->imu.gyro_b : Vector3d::Constant(kNaN);
      m.accel_m_s2 = i->imu.valid() ? i->imu.accel_b : Vector3d::Constant(kNaN);
      imu.push_back(m);
      const bool ok = i->incl.n_valid > 0;
      incl.push_back({i->incl.t_ns, ok ? i->incl.roll_rad : kNaN, ok ? i->incl.pitch_rad : kNaN});
    } else if (const auto* f = std::get_if<sensors::GnssSample>(&e)) {
      *kind++ = 1;
      filter::GnssMeasurement m;
      m.t_ns = f->t_ns;
      m.quality = f->fix;
      if (f->p_n) {
        m.has_position = true;
        m.p_n_m = *f->p_n;
        m.sigma_north_m = f->sigma_p_n(0);
        m.sigma_east_m = f->sigma_p_n(1);
        m.sigma_down_m = f->sigma_p_n(2);
      }
      if (f->heading_rad) {
        m.has_heading = true;
        m.heading_rad = core::wrap_angle(*f->heading_rad);
        if (f->heading_sigma_rad)
          m.sigma_heading_rad = *f->heading_sigma_rad;
      }
      if (f->v_ne) {
        m.has_velocity = true;
        m.v_n_m_s = *f->v_ne;
        if (f->v_sigma_m_per_s)
          m.sigma_velocity_m_s = *f->v_sigma_m_per_s;
      }
      fixes.push_back(m);
    } else {
      *kind++ = 2;
      thr.push_back(std::get<filter::ThrusterMeasurement>(e));
    }
  }
  using I = filter::ImuMeasurement;
  using C = filter::InclinometerMeasurement;
  using G = filter::GnssMeasurement;
  using T = filter::ThrusterMeasurement;
  py::dict di, dc, dg, dt;
  di["t_ns"] = column<std::int64_t>(imu, [](const I& m) { return m.t_ns; });
  di["gyro"] = rows3(imu, [](const I& m) -> const Eigen::Vector3d& { return m.gyro_rad_s; });
  di["accel"] = rows3(imu, [](const I& m) -> const Eigen::Vector3d& { return m.accel_m_s2; });
  dc["t_ns"] = column<std::int64_t>(incl, [](const C& m) { return m.t_ns; });
  dc["roll_rad"] = column<double>(incl, [](const C& m) { return m.roll_rad; });
  dc["pitch_rad"] = column<double>(incl, [](const C& m) { return m.pitch_rad; });
  const Vector3d nan3 = Vector3d::Constant(kNaN);
  dg["t_ns"] = column<std::int64_t>(fixes, [](const G& m) { return m.t_ns; });
  py::list quality;
  for (const G& m : fixes)
    quality.append(fix_quality_name(m.quality));
  dg["quality"] = quality;
  dg["p_n"] = rows3(fixes, [&nan3](const G& m) -> const Eigen::Vector3d& {
    return m.has_position ? m.p_n_m : nan3;
  });
  dg["heading_rad"] =
      column<double>(fixes, [](const G& m) { return m.has_heading ? m.heading_rad : kNaN; });
  py::array_t<double> v({static_cast<py::ssize_t>(fixes.size()), py::ssize_t{2}});
  auto vr = v.mutable_unchecked<2>();
  for (std::size_t k = 0; k < fixes.size(); ++k)
    for (int j = 0; j < 2; ++j)
      vr(static_cast<py::ssize_t>(k), j) = fixes[k].has_velocity ? fixes[k].v_n_m_s(j) : kNaN;
  dg["v_n"] = v;
  dg["sigma_north_m"] = column<double>(fixes, [](const G& m) { return m.sigma_north_m; });
  dg["sigma_east_m"] = column<double>(fixes, [](const G& m) { return m.sigma_east_m; });
  dg["sigma_down_m"] = column<double>(fixes, [](const G& m) { return m.sigma_down_m; });
  dg["sigma_heading_rad"] = column<double>(fixes, [](const G& m) { return m.sigma_heading_rad; });
  dg["sigma_velocity_m_s"] = column<double>(fixes, [](const G& m) { return m.sigma_velocity_m_s; });
  dt["t_ns"] = column<std::int64_t>(thr, [](const T& m) { return m.t_ns; });
  dt["f_N"] = column<double>(thr, [](const T& m) { return m.f_N; });
  dt["alpha_rad"] = column<double>(thr, [](const T& m) { return m.alpha_rad; });
  py::dict d;
  d["imu"] = di;
  d["inclinometer"] = dc;
  d["gnss"] = dg;
  d["thruster"] = dt;
  d["order"] = order;
  return d;
}

// The navigation pipeline over a recording as `asvnav filter` runs it (io/pipeline_config.h),
// on this thread: every epoch's row of estimates.csv, as arrays.
py::dict filter_recording(const Path& recording, const std::string& estimator,
                          const std::optional<Path>& config, const std::optional<Path>& vessel,
                          const std::optional<Path>& stim300, const std::optional<Path>& gnss) {
  io::FilterConfig fc;
  const nav::PipelineOptions po =
      io::pipeline_options(pipeline_files(config, vessel, stim300, gnss), estimator, fc);
  io::RecordingReader rec(recording.string());
  std::vector<filter::Estimate> est;
  std::vector<Vector3d> cf;
  std::vector<double> heave;
  nav::PipelineStats stats;
  filter::Counters counters;
  {
    py::gil_scoped_release release;
    rec.check_index();
    nav::Pipeline p(po);
    nav::SolutionMaker solution(nav::SolutionOptions{}, fc.ekf); // its heave: of the CG
    p.set_epoch_sink([&](const nav::PipelineEpoch& e) {
      const filter::Estimate& k = e.navigation();
      est.push_back(k);
      cf.push_back(e.complementary.x.segment<3>(filter::StateID::kAtt));
      heave.push_back(
          solution.update(k, e.imu, p.gnss_reference(), p.utc_clock(), p.last_fix()).heave_m);
    });
    io::RecordingSource source(rec);
    nav::DeviceChunk c;
    while (source(c))
      p.feed(c.device, c.bytes, c.t_ns);
    p.finish();
    stats = p.stats();
    counters = p.navigation().counters();
  }
  using E = filter::Estimate;
  const auto n = static_cast<py::ssize_t>(est.size());
  py::array_t<double> eta({n, py::ssize_t{6}}), nu({n, py::ssize_t{6}}),
      sigma_eta({n, py::ssize_t{6}}), sigma_nu({n, py::ssize_t{6}}), cf_att({n, py::ssize_t{3}});
  auto a = eta.mutable_unchecked<2>(), b = nu.mutable_unchecked<2>(),
       sa = sigma_eta.mutable_unchecked<2>(), sb = sigma_nu.mutable_unchecked<2>(),
       c = cf_att.mutable_unchecked<2>();
  py::list modes;
  for (py::ssize_t i = 0; i < n; ++i) {
    const E& e = est[static_cast<std::size_t>(i)];
    for (int j = 0; j < 6; ++j) {
      a(i, j) = e.x(filter::StateID::kPos + j);
      b(i, j) = e.x(filter::StateID::kVel + j);
      sa(i, j) = e.sigma(filter::StateID::kPos + j);
      sb(i, j) = e.sigma(filter::StateID::kVel + j);
    }
    for (int j = 0; j < 3; ++j)
      c(i, j) = cf[static_cast<std::size_t>(i)](j);
    modes.append(mode_name(e.mode));
  }
  py::dict d;
  d["t_ns"] = column<std::int64_t>(est, [](const E& e) { return e.t_ns; });
  d["t"] = column<double>(est, [](const E& e) { return ns_to_s(e.t_ns); });
  d["eta"] = eta;
  d["nu"] = nu;
  d["sigma_eta"] = sigma_eta;
  d["sigma_nu"] = sigma_nu;
  d["mode"] = modes;
  d["time_since_fix_s"] = column<double>(est, [](const E& e) { return e.time_since_fix_s; });
  d["nis_imu"] = column<double>(est, [](const E& e) { return e.nis_imu; });
  d["nis_inclinometer"] = column<double>(est, [](const E& e) { return e.nis_inclinometer; });
  d["nis_gnss_position"] = column<double>(est, [](const E& e) { return e.nis_gnss_position; });
  d["nis_gnss_heading"] = column<double>(est, [](const E& e) { return e.nis_gnss_heading; });
  d["nis_gnss_velocity"] = column<double>(est, [](const E& e) { return e.nis_gnss_velocity; });
  d["cf_att"] = cf_att;
  d["heave_m"] = vector_array(heave);
  d["counters"] = counters_dict(counters);
  py::dict st;
  st["imu_samples"] = stats.imu_samples;
  st["imu_samples_invalid"] = stats.imu_samples_invalid;
  st["inclinometer_samples"] = stats.inclinometer_samples;
  st["gnss_epochs"] = stats.gnss_epochs;
  st["encoder_lines"] = stats.encoder_lines;
  st["encoder_lines_bad"] = stats.encoder_lines_bad;
  d["stats"] = st;
  return d;
}

// ---- 4. Allan deviation and whiteness ----

analysis::TauSpacing spacing_from(const std::string& s) {
  return analysis::parse_tau_spacing(s);
}

py::dict allan(const Array& y, double tau0_s, const std::string& spacing,
               const std::optional<std::vector<std::size_t>>& factors, double confidence,
               std::optional<int> alpha, bool phase) {
  std::vector<double> v = as_vector(y, "allan_deviation");
  if (phase)
    v = analysis::phase_to_rate(v, tau0_s);
  analysis::AllanOptions o;
  o.tau0_s = tau0_s;
  o.spacing = spacing_from(spacing);
  if (factors)
    o.factors = *factors;
  o.confidence = confidence;
  o.alpha = alpha;
  std::vector<analysis::AllanPoint> c;
  {
    py::gil_scoped_release release;
    c = analysis::allan_deviation(std::span<const double>(v), o);
  }
  using P = analysis::AllanPoint;
  py::dict d;
  d["m"] = column<std::int64_t>(c, [](const P& p) { return p.m; });
  d["tau_s"] = column<double>(c, [](const P& p) { return p.tau_s; });
  d["n"] = column<std::int64_t>(c, [](const P& p) { return p.n; });
  d["n_adev"] = column<std::int64_t>(c, [](const P& p) { return p.n_adev; });
  d["adev"] = column<double>(c, [](const P& p) { return p.adev; });
  d["oadev"] = column<double>(c, [](const P& p) { return p.oadev; });
  d["alpha"] = column<std::int64_t>(c, [](const P& p) { return p.alpha; });
  d["alpha_identified"] = column<bool>(c, [](const P& p) { return p.alpha_identified; });
  d["edf"] = column<double>(c, [](const P& p) { return p.edf; });
  d["oadev_lo"] = column<double>(c, [](const P& p) { return p.oadev_lo; });
  d["oadev_hi"] = column<double>(c, [](const P& p) { return p.oadev_hi; });
  const analysis::NoiseCoefficients k = analysis::noise_coefficients(c);
  py::dict nc;
  nc["quantization"] = opt(k.quantization);
  nc["random_walk"] = opt(k.random_walk);
  nc["rate_random_walk"] = opt(k.rate_random_walk);
  nc["bias_instability_min"] = k.bias_instability_min;
  nc["bias_instability_ieee"] = k.bias_instability_ieee;
  nc["tau_bias_instability_s"] = k.tau_bias_instability_s;
  d["coefficients"] = nc;
  return d;
}

py::dict portmanteau(const analysis::PortmanteauResult& r) {
  py::dict d;
  d["lag"] = r.lag;
  d["q"] = r.q;
  d["df"] = r.df;
  d["p"] = r.p;
  return d;
}

py::dict whiteness(const Array& x, const std::vector<std::size_t>& lags, std::size_t acf_lags) {
  const std::vector<double> v = as_vector(x, "whiteness");
  const analysis::WhitenessReport r = analysis::whiteness(v, lags, acf_lags);
  py::dict d;
  d["n"] = r.n;
  d["acf"] = vector_array(r.acf);
  d["acf_bound"] = r.acf_bound;
  py::list lb, bp;
  for (const auto& p : r.ljung_box)
    lb.append(portmanteau(p));
  for (const auto& p : r.box_pierce)
    bp.append(portmanteau(p));
  d["ljung_box"] = lb;
  d["box_pierce"] = bp;
  py::dict mo;
  mo["n"] = r.moments.n;
  mo["mean"] = r.moments.mean;
  mo["variance"] = r.moments.variance;
  mo["skewness"] = r.moments.skewness;
  mo["kurtosis"] = r.moments.kurtosis;
  d["moments"] = mo;
  py::dict jb;
  jb["statistic"] = r.jarque_bera.statistic;
  jb["p"] = r.jarque_bera.p;
  d["jarque_bera"] = jb;
  d["acf_outside_fraction"] = r.acf_outside_fraction;
  return d;
}

// ---- 5. the Monte Carlo study ----

// The study of `asvnav montecarlo` from the same files (io::load_montecarlo_study), without its
// output files: returns summary.json's content with the whiteness of run 0's residuals.
py::object montecarlo(const Path& scenario, std::size_t runs, std::optional<std::uint64_t> seed,
                      unsigned threads, const std::optional<Path>& config,
                      const std::optional<Path>& filter_file, const std::optional<Path>& vessel,
                      const std::optional<Path>& stim300, const std::optional<Path>& gnss,
                      const std::vector<std::string>& estimators) {
  if (runs == 0)
    throw UsageError("runs must be at least 1");
  io::MonteCarloInputs in;
  in.scenario_file = scenario.string();
  in.vessel_file = vessel ? vessel->string() : "";
  in.stim300_file = stim300 ? stim300->string() : "";
  in.gnss_file = gnss ? gnss->string() : "";
  in.config_file = config ? config->string() : "";
  in.filter_file = filter_file ? filter_file->string() : "";
  in.seed = seed;
  in.estimators = estimators;
  in.estimators_option = "estimators";
  const eval::MonteCarloSetup setup = io::load_montecarlo_study(in).setup;
  eval::RunnerOptions ro;
  ro.runs = runs;
  ro.threads = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  ro.label = "montecarlo " + setup.scenario.name;
  io::MonteCarloMeta meta;
  meta.scenario_name = setup.scenario.name;
  meta.scenario_file = scenario.string();
  meta.duration_s = setup.scenario.duration_s;
  meta.seed = setup.seed;
  meta.threads = ro.threads;
  io::Json j;
  {
    py::gil_scoped_release release;
    const eval::StudyResult R = eval::run_study(setup, 0, ro, &meta.statistics_wall_s);
    j = io::montecarlo_summary(R, meta, io::montecarlo_whiteness_rows(R.residuals));
  }
  return json_to_python(j);
}

} // namespace

PYBIND11_MODULE(asvnav, m) {
  m.doc() = "asvnav: state estimation of an autonomous survey vessel (docs/library.md, Python)";
  m.attr("__version__") = ASVNAV_VERSION;

  // asvnav's exceptions, with the C++ message: Error (a RuntimeError) and its subclasses, each
  // also a subclass of the Python exception of its kind. The classes live as long as the
  // process (plain references, never released: no destructor runs after the interpreter ends).
  static PyObject* const error = PyErr_NewException("asvnav.Error", PyExc_RuntimeError, nullptr);
  m.attr("Error") = py::handle(error);
  auto sub = [&m](const char* name, PyObject* kind) {
    PyObject* e =
        PyErr_NewException((std::string("asvnav.") + name).c_str(),
                           py::make_tuple(py::handle(error), py::handle(kind)).ptr(), nullptr);
    m.attr(name) = py::handle(e);
    return e;
  };
  static PyObject* const config_error = sub("ConfigError", PyExc_ValueError);
  static PyObject* const usage_error = sub("UsageError", PyExc_ValueError);
  static PyObject* const file_error = sub("FileError", PyExc_OSError);
  static PyObject* const domain_error = sub("DomainError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p)
        std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error, e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(usage_error, e.what());
    } catch (const FileError& e) {
      PyErr_SetString(file_error, e.what());
    } catch (const DomainError& e) {
      PyErr_SetString(domain_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error, e.what());
    }
  });

  m.def("simulate", &simulate, py::arg("scenario"), py::arg("vessel") = py::none(),
        py::arg("seed") = py::none(), py::arg("output_rate_hz") = 200.0, py::arg("raw") = false,
        py::arg("stim300") = py::none(), py::arg("gnss") = py::none(),
        py::arg("recording") = py::none(),
        "The truth of a scenario (a file, or a dict in the file's schema) as asvnav simulate "
        "integrates it (full 6-DOF model, RK4 at the scenario's rk4_rate_hz sampled at its "
        "rate_hz), at output_rate_hz: dict of t [s], t_ns, eta (N x 6) [m, rad], nu (N x 6) "
        "[m/s, rad/s], nu_dot (N x 6), thrust_N, thruster_angle_rad, throttle_lever_rad (the "
        "columns of truth.csv), scenario, seed. raw=True also emulates the sensors (asvnav "
        "simulate --raw; sensor files stim300, gnss): raw = {stim300, gnss, encoders: {data "
        "(bytes), chunk_t_ns, chunk_offset}}. recording=DIR also writes them as a recording "
        "folder with DIR/truth.csv, for asvnav filter.");

  m.def("decode_stim300", &decode_stim300, py::arg("data"), py::arg("datagram") = 0x93,
        py::arg("gyro") = "rate", py::arg("acc_range") = 10, py::arg("chunk_t_ns") = py::none(),
        py::arg("chunk_offset") = py::none(),
        "STIM300 normal-mode datagrams in a byte string (asvnav decode stim300), received as "
        "chunks starting at chunk_offset at host times chunk_t_ns [ns] (default: one chunk at "
        "0): dict of t_ns (the receive time of each datagram's last byte), counter, latency_us, "
        "valid, gyro (N x 3) [rad/s or rad], status_gyro, acc, incl "
        "(N x 3) [m/s^2] with their status, temperatures [deg C] where the datagram has them, "
        "and the framer's stats.");
  m.def("decode_nmea", &decode_nmea, py::arg("data"),
        py::arg("max_line") = protocol::NmeaOptions{}.max_line_length,
        py::arg("chunk_t_ns") = py::none(), py::arg("chunk_offset") = py::none(),
        "NMEA 0183 sentences in a byte string (asvnav decode nmea), chunks as decode_stim300 "
        "takes them: dict of records (a list of dicts with the keys of decode nmea --json), "
        "t_ns (each record's receive time) and stats (accepted, rejected by reason).");
  m.def("parse_nmea", &parse_nmea_line, py::arg("line"),
        py::arg("max_line") = protocol::NmeaOptions{}.max_line_length,
        "One NMEA sentence -> dict; ValueError with the reason when it is not accepted.");

  py::class_<PyIns> ins(m, "Ins", "The strapdown INS with its 31-state error filter, stepwise.");
  bind_estimator(ins);
  ins.def(
         "state", [](const PyIns& w) { return ins_state_dict(w.f.state()); },
         "The nominal state: p_n, v_n (IMU) [m, m/s], q_nb (w, x, y, z), R_nb, b_g, b_a, c_n, "
         "nu_m, a_m, k_g, m_g, e_g.")
      .def(
          "P", [](const PyIns& w) { return to_array(w.f.P()); },
          "The error covariance (31 x 31, in the order of filter::InsErrorID; states that are "
          "left out have zero rows and columns).");

  py::class_<PyEkf> ekf(m, "Ekf",
                        "The thesis's EKF (37 states, with its start for the water current: a bank "
                        "of EKFs for the first seconds), stepwise.");
  bind_estimator(ekf);
  ekf.def(
         "state", [](const PyEkf& w) { return to_array(w.f.x()); },
         "The state vector (37, in the order of filter::StateID; the bank's mixture while it "
         "runs).")
      .def(
          "P", [](const PyEkf& w) { return to_array(w.f.P()); },
          "The covariance (37 x 37; the bank's mixture while it runs).");

  m.def("recording_measurements", &recording_measurements, py::arg("recording"),
        py::arg("stim300") = py::none(), py::arg("gnss") = py::none(),
        py::arg("vessel") = py::none(),
        "The estimators' inputs decoded from a recording folder as asvnav filter decodes it: "
        "dict of imu (t_ns, gyro, accel), inclinometer (t_ns, roll_rad, pitch_rad; one per IMU "
        "sample), gnss (t_ns, quality, p_n, heading_rad, v_n, sigmas; NaN: absent), thruster "
        "(t_ns, f_N, alpha_rad) and order (0 IMU, 1 GNSS, 2 thruster, in processing order).");

  m.def("filter_recording", &filter_recording, py::arg("recording"), py::arg("estimator") = "ins",
        py::arg("config") = py::none(), py::arg("vessel") = py::none(),
        py::arg("stim300") = py::none(), py::arg("gnss") = py::none(),
        "The navigation pipeline over a recording folder as asvnav filter runs it (decoding, "
        "the estimator ins or ekf, the complementary filter, the heave): dict of t [s], t_ns, "
        "eta, nu, sigma_eta, sigma_nu (N x 6), mode, time_since_fix_s, nis_*, cf_att (N x 3), "
        "heave_m (the columns of estimates.csv), the estimator's counters and the decoders' "
        "stats.");

  m.def("allan_deviation", &allan, py::arg("y"), py::arg("tau0_s") = 1.0,
        py::arg("spacing") = "octave", py::arg("factors") = py::none(),
        py::arg("confidence") = analysis::AllanOptions{}.confidence, py::arg("alpha") = py::none(),
        py::arg("phase") = false,
        "Allan deviation of rate samples y (phase=True: phase samples, differenced first): dict "
        "of arrays m, tau_s, n, n_adev, adev (non-overlapped), oadev (overlapped), alpha, edf, "
        "oadev_lo, oadev_hi, and the IEEE 952 coefficients.");
  m.def(
      "autocorrelation",
      [](const Array& x, std::size_t max_lag) {
        return vector_array(analysis::autocorrelation(as_vector(x, "autocorrelation"), max_lag));
      },
      py::arg("x"), py::arg("max_lag"),
      "Biased, demeaned sample autocorrelation r_1 .. r_max_lag.");
  m.def(
      "whiteness",
      [](const Array& x, const py::object& lags, std::size_t acf_lags) {
        std::vector<std::size_t> l;
        for (const py::handle h : lags)
          l.push_back(h.cast<std::size_t>());
        return whiteness(x, l, acf_lags);
      },
      py::arg("x"), py::arg("lags") = py::make_tuple(10, 20), py::arg("acf_lags") = 20,
      "ACF with the white-noise bound, Ljung-Box and Box-Pierce at each lag, moments and "
      "Jarque-Bera (asvnav whiteness).");
  m.def(
      "block_average",
      [](const Array& x, std::size_t f) {
        return vector_array(analysis::block_average(as_vector(x, "block_average"), f));
      },
      py::arg("x"), py::arg("factor"));
  m.def(
      "decimate",
      [](const Array& x, std::size_t f) {
        return vector_array(analysis::decimate(as_vector(x, "decimate"), f));
      },
      py::arg("x"), py::arg("factor"));

  m.def("montecarlo", &montecarlo, py::arg("scenario"), py::arg("runs") = 200,
        py::arg("seed") = py::none(), py::arg("threads") = 0, py::arg("config") = py::none(),
        py::arg("filter") = py::none(), py::arg("vessel") = py::none(),
        py::arg("stim300") = py::none(), py::arg("gnss") = py::none(),
        py::arg("estimators") = std::vector<std::string>{},
        "The Monte Carlo study of asvnav montecarlo (files as its options; estimators as "
        "--estimators, empty: the configuration's): summary.json's content as a dict.");
}
