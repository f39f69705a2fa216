#include "railquake/study/line_response.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "railquake/base/json.h"

#include "../io/integrator_section.h"
#include "../io/yaml_schema.h"
#include "railquake/integrators/observer.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/io/line_file.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/system/assembler.h"

namespace railquake {

namespace {

// Watches the joints' kink angles on every accepted output (the blocks keep their own extremes).
class JointWatcher final : public Observer {
 public:
  JointWatcher(const Viaduct& v, const Assembler& a) : v_(v), a_(a), max_(static_cast<std::size_t>(v.num_joints()), 0.0) {
    q_.assign(static_cast<std::size_t>(a.system().num_dofs()), 0.0);
  }
  bool on_output(double, std::span<const double> y, std::span<const double>) override {
    for (std::size_t d = 0; d < q_.size(); ++d) q_[d] = y[static_cast<std::size_t>(a_.q_index(static_cast<DofId>(d)))];
    for (int j = 0; j < v_.num_joints(); ++j)
      max_[static_cast<std::size_t>(j)] = std::max(max_[static_cast<std::size_t>(j)], std::abs(v_.joint_angle(q_, j)));
    return true;
  }
  const std::vector<double>& max() const { return max_; }

 private:
  const Viaduct& v_;
  const Assembler& a_;
  std::vector<double> q_, max_;
};

}  // namespace

LineResponseResult run_line_response_motion(const LineResponseStudy& study, std::size_t k) {
  const auto t0 = std::chrono::steady_clock::now();
  const LineResponseMotion& m = study.motions.at(k);
  LineResponseResult out;
  out.motion = m.name;
  const GroundMotion g = load_motion(m.spec);
  const IntensityMeasures im = intensity_measures(g);
  out.pga = im.pga;
  out.pgv = im.pgv;
  System sys;
  Viaduct v(sys, study.line, study.structure, &g);
  Assembler a(sys);
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  IdaOptions o = study.ida;
  double max_delay = 0.0;
  for (int i = 0; i < v.num_blocks(); ++i) max_delay = std::max(max_delay, v.delay(i));
  o.t_end = study.t_end > 0.0 ? study.t_end : g.duration() + max_delay;
  JointWatcher joints(v, a);
  out.summary = IdaIntegrator(o).run(a, y, yp, &joints);
  for (int i = 0; i < v.num_blocks(); ++i) {
    if (!v.has_dofs(i)) continue;
    const StructureBlock& b = study.line.blocks[static_cast<std::size_t>(i)];
    const BlockSupport* s = v.support(i);
    BlockResult r;
    r.id = b.id;
    r.type = b.type;
    r.x_centre = b.x_centre();
    r.kh = b.kh;
    r.teq = b.teq;
    r.delay = v.delay(i);
    r.max_displacement = s->max_relative_displacement();
    r.residual = s->parameters().law == SupportLaw::trilinear ? s->lateral_law().displacement() : 0.0;
    r.ductility = s->parameters().law == SupportLaw::trilinear ? s->lateral_law().ductility()
                                                               : r.max_displacement / s->parameters().skeleton.yield_displacement();
    r.ultimate_exceeded = s->parameters().law == SupportLaw::trilinear && s->lateral_law().ultimate_exceeded();
    r.max_yaw = s->max_yaw();
    out.blocks.push_back(r);
  }
  for (int j = 0; j < v.num_joints(); ++j) {
    JointResult r;
    r.x = v.joint_x(j);
    r.left = study.line.blocks[static_cast<std::size_t>(j)].id;
    r.right = study.line.blocks[static_cast<std::size_t>(j + 1)].id;
    r.max_angle = joints.max()[static_cast<std::size_t>(j)];
    out.joints.push_back(r);
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

using io_detail::Bound;
using io_detail::MapReader;
using io_detail::SchemaContext;

LineResponseStudy parse_line_response_study(const std::string& text, const std::string& file) {
  const SchemaContext ctx(file);
  const YAML::Node doc = io_detail::load_single_document(ctx, text, "study file");
  const MapReader top(ctx, doc, "the study file",
                      {"study", "name", "description", "line", "motions", "structure", "wave", "ida", "t_end"});
  top.choice("study", {"line_response"});
  LineResponseStudy st;
  st.file = file;
  st.source_hash = fnv1a64(text);
  st.name = top.string_or("name", st.name);
  std::filesystem::path lp(top.string("line"));
  if (lp.is_relative()) lp = std::filesystem::path(file).parent_path() / lp;
  st.line_file = lp.lexically_normal().string();
  st.line_hash = fnv1a64(
      io_detail::read_file_bytes(st.line_file, "line file '" + st.line_file + "'", &ctx, top.value_location("line")));
  st.line = load_line(st.line_file);

  {
    const std::vector<YAML::Node> nodes = top.sequence("motions");
    auto named = io_detail::read_named_motions(top, "motions");
    for (std::size_t i = 0; i < named.size(); ++i) {
      LineResponseMotion m{named[i].first, std::move(named[i].second), YAML::Dump(nodes[i])};
      for (const std::string& f : {m.spec.record, m.spec.synthesis})
        if (!f.empty()) m.input_text += "\nfile fnv1a64:" + std::to_string(fnv1a64(io_detail::read_file_bytes(f, "motion file '" + f + "'")));
      st.motions.push_back(std::move(m));
    }
  }
  io_detail::read_structure_sections(top, st.structure);
  if (std::string e; !st.structure.IsValid(&e)) ctx.fail(top.location(), "invalid structure options: " + e, "structure-option");
  st.ida.rtol = 1e-4;  // maxima to ~0.1 % (the block tests)
  st.ida.atol = 1e-7;
  st.ida.max_steps = 10000000;
  io_detail::read_ida_section(top, st.ida);
  st.ida.output_interval = 0.01;  // joints watched every 10 ms (a tenth of the shortest period)
  st.t_end = top.number_or("t_end", 0.0, Bound::positive);
  return st;
}

LineResponseStudy load_line_response_study(const std::string& path) {
  return parse_line_response_study(io_detail::read_file_bytes(path, "study file"), path);
}

std::string line_response_blocks_csv(const std::vector<LineResponseResult>& results) {
  std::ostringstream s;
  s.precision(10);
  s << "motion,id,type,x_centre_m,kh,teq_s,delay_s,max_displacement_m,residual_m,ductility,ultimate_exceeded,max_yaw_rad\n";
  for (const auto& r : results)
    for (const auto& b : r.blocks)
      s << r.motion << "," << b.id << "," << to_string(b.type) << "," << b.x_centre << "," << b.kh << "," << b.teq << ","
        << b.delay << "," << b.max_displacement << "," << b.residual << "," << b.ductility << ","
        << (b.ultimate_exceeded ? 1 : 0) << "," << b.max_yaw << "\n";
  return s.str();
}

std::string line_response_joints_csv(const std::vector<LineResponseResult>& results) {
  std::ostringstream s;
  s.precision(10);
  s << "motion,x_m,left,right,max_angle_rad\n";
  for (const auto& r : results)
    for (const auto& j : r.joints) s << r.motion << "," << j.x << "," << j.left << "," << j.right << "," << j.max_angle << "\n";
  return s.str();
}

std::string line_response_json(const LineResponseStudy& study, const std::vector<LineResponseResult>& results) {
  std::ostringstream s;
  s.precision(10);
  s << "{\n  \"study\": \"line_response\",\n  \"name\": \"" << json_escape(study.name) << "\",\n  \"file\": \""
    << json_escape(study.file) << "\",\n  \"source_hash\": \"" << std::hex << study.source_hash << std::dec
    << "\",\n  \"line\": \"" << json_escape(study.line_file) << "\",\n  \"blocks\": " << study.line.blocks.size()
    << ",\n  \"motions\": [\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    double dmax = 0, amax = 0, duct = 0;
    for (const auto& b : r.blocks) { dmax = std::max(dmax, b.max_displacement); duct = std::max(duct, b.ductility); }
    for (const auto& j : r.joints) amax = std::max(amax, j.max_angle);
    s << "    {\"name\": \"" << json_escape(r.motion) << "\", \"pga_m_s2\": " << r.pga << ", \"pgv_m_s\": " << r.pgv
      << ", \"max_displacement_m\": " << dmax << ", \"max_ductility\": " << duct << ", \"max_joint_angle_rad\": " << amax
      << ", \"wall_seconds\": " << r.wall_seconds << ", \"summary\": " << r.summary.to_json() << "}"
      << (k + 1 < results.size() ? "," : "") << "\n";
  }
  s << "  ]\n}\n";
  return s.str();
}

}  // namespace railquake
