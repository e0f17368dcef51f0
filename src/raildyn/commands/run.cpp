#include "raildyn/commands/run.hpp"

#include <chrono>
#include <memory>

#include "raildyn/core/interrupt.hpp"
#include "raildyn/io/hdf5_writer.hpp"
#include "raildyn/io/noise_writer.hpp"
#include "raildyn/io/output_units.hpp"
#include "raildyn/io/result_writer.hpp"
#include "raildyn/simulation/channels.hpp"
#include "raildyn/simulation/impact_noise.hpp"
#include "raildyn/simulation/resources.hpp"

namespace raildyn {

namespace {

/// Passes every call on to two recorders (the file and RunRequest::also_record).
class TeeRecorder final : public Recorder {
 public:
  TeeRecorder(Recorder* a, Recorder* b) : a_(a), b_(b) {}
  void begin(const std::vector<std::string>& c) override { a_->begin(c), b_->begin(c); }
  void record(const std::vector<double>& row) override { a_->record(row), b_->record(row); }
  void end() override { a_->end(), b_->end(); }

 private:
  Recorder *a_, *b_;
};

/// The rows a run records (as the Python MemoryRecorder reserves).
std::size_t expected_rows(const CaseSpec& spec) {
  return static_cast<std::size_t>(step_count(spec) / std::max(1, spec.output.every) + 2);
}

/// The impact noise of a completed run from the records `noise` kept (RunResult::noise).
void add_noise(const CaseSpec& spec, RailVelocityRecorder& noise, RunResult& result) {
  if (result.summary.interrupted) return;
  const auto start = std::chrono::steady_clock::now();
  NoiseResult n =
      impact_noise(noise.take_records(1 / (spec.time.time_step * spec.output.every)), *spec.noise, &result.noise_fast);
  n.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.noise = std::move(n);
}

}  // namespace

PreparedRun prepare_run(const RunRequest& request) {
  PreparedRun p;
  p.case_name = request.case_file;
  p.loaded = request.case_text ? load_case_text(*request.case_text, request.case_file, request.sets)
                               : load_case(request.case_file, request.sets);
  return p;
}

RunResult execute_run(const PreparedRun& prepared, const RunRequest& request) {
  const CaseSpec& spec = prepared.loaded.spec;
  if (!request.allow_large) check_resources(spec, prepared.case_name);
  OutputFolder folder(request.output, request.force);
  const RemoveOnForcedExit cleanup(folder.file("").string());  // a second Ctrl-C leaves nothing behind
  // The time series: timeseries.csv, or timeseries.h5 with [output] format = "hdf5".
  std::unique_ptr<CsvRecorder> csv;
  std::unique_ptr<Hdf5Recorder> h5;
  if (spec.output.format == OutputSpec::Format::hdf5)
    h5 = std::make_unique<Hdf5Recorder>(folder.file("timeseries.h5"));
  else
    csv = std::make_unique<CsvRecorder>(folder.file("timeseries.csv"));
  Recorder* const file_recorder = h5 ? static_cast<Recorder*>(h5.get()) : csv.get();
  const auto filter = output_filter(spec, file_recorder);  // [output] units, window
  Recorder* const recorder = filter ? filter.get() : file_recorder;
  TeeRecorder tee(recorder, request.also_record);
  Recorder* const downstream = request.also_record ? static_cast<Recorder*>(&tee) : recorder;
  // [noise]: keeps the rail, sleeper and wheel records (impact_noise.hpp), in SI
  // and over the whole run, before the units and window of the file; the probes
  // the noise added go no further.
  std::unique_ptr<RailVelocityRecorder> noise;
  if (spec.noise)
    noise = std::make_unique<RailVelocityRecorder>(downstream, *spec.noise, spec.output.probes, expected_rows(spec),
                                                   spec.contact.springs);
  Recorder* const first = noise ? static_cast<Recorder*>(noise.get()) : downstream;

  RunResult result;
  result.summary = run(spec, first, request.progress);
  write_postprocess_files(folder, result.summary);
  auto summary_doc = summary_json(result.summary, spec, prepared.loaded.effective, prepared.case_name);
  if (noise) add_noise(spec, *noise, result);
  if (result.noise) {
    write_noise(folder, *spec.noise, *result.noise);
    write_noise_time(folder, *spec.noise, *result.noise, result.noise_fast);
    summary_doc["noise"] = noise_summary(*spec.noise, *result.noise);
  }
  write_json(folder.file("summary.json"), summary_doc);
  if (h5) {
    h5->write_summary(summary_doc.dump(2));
    h5->close();
  }
  folder.commit();
  result.warnings = run_warnings(result.summary);
  result.output = request.output;
  return result;
}

RunResult run_in_memory(const PreparedRun& prepared, Recorder* recorder, const std::function<void(double)>& progress) {
  const CaseSpec& spec = prepared.loaded.spec;
  std::unique_ptr<RailVelocityRecorder> noise;
  if (spec.noise)
    noise = std::make_unique<RailVelocityRecorder>(recorder, *spec.noise, spec.output.probes, expected_rows(spec),
                                                   spec.contact.springs);
  RunResult result;
  result.summary = run(spec, noise ? static_cast<Recorder*>(noise.get()) : recorder, progress);
  if (noise) add_noise(spec, *noise, result);
  result.warnings = run_warnings(result.summary);
  return result;
}

}  // namespace raildyn
