// ldvrig modbus read|write: one quantity of a bench device by its map name, in SI units, for
// bringing a bench up. A read writes nothing; a write is checked against the map (read-only
// quantities) and the station's soft limits before anything is sent, and is read back.
#include <fmt/format.h>

#include "bench_args.hpp"
#include "bench_wait_option.hpp"
#include "commands.hpp"
#include "ldvrig/rig/bench/quantity_write.hpp"

namespace ldvrig::app {

namespace {

const char* type_name(rig::RegisterType t) {
  switch (t) {
    case rig::RegisterType::kU16: return "u16";
    case rig::RegisterType::kI16: return "i16";
    case rig::RegisterType::kU32: return "u32";
    case rig::RegisterType::kI32: return "i32";
    case rig::RegisterType::kF32: return "f32";
    case rig::RegisterType::kBit: return "bit";
  }
  return "?";
}

// A bit (a coil, a discrete input) is true or false; a register's value a number in its unit.
nlohmann::json quantity_json(const std::string& device, const rig::Quantity& q, double value) {
  const bool bit = q.type == rig::RegisterType::kBit;
  return {{"device", device},
          {"quantity", q.name},
          {"value", bit ? nlohmann::json(value != 0.0) : nlohmann::json(value)},
          {"unit", q.unit},
          {"table", std::string(rig::info(q.table).key)},
          {"address", q.address},
          {"words", q.words()},
          {"type", type_name(q.type)},
          {"scale", q.scale},
          {"offset", q.offset},
          {"writable", q.writable}};
}

// "stage tilt_position   0.0123 rad   holding register 102..103 i32 x 1.74533e-06 + 0": the value in
// the map's unit (none for a code, a bit field or a ratio), then where it came from; a bit is 0 or 1
// ("io guard_closed   1   discrete input 0").
void print_quantity(const std::string& device, const rig::Quantity& q, double value) {
  const std::string_view table = rig::info(q.table).name;
  if (q.type == rig::RegisterType::kBit) {
    fmt::print("{} {:<22} {:>16} {:<8} {} {}{}\n", device, q.name, value != 0.0 ? 1 : 0, "", table, q.address, q.writable ? "  rw" : "");
    return;
  }
  fmt::print("{} {:<22} {:>16.9g} {:<8} {} {}{} {} x {:g} + {:g}{}\n", device, q.name, value, q.unit, table, q.address,
             q.words() == 2 ? ".." + std::to_string(q.address + 1) : "", type_name(q.type), q.scale, q.offset, q.writable ? "  rw" : "");
}

struct QuantityArgs : BenchArgs {
  std::string device;
  std::optional<std::string> quantity;
  double value = 0.0;
};

void add_quantity_options(CLI::App* cmd, QuantityArgs& a, bool quantity_required) {
  add_bench_options(cmd, a);
  cmd->add_option("device", a.device, "stage or belt; tilt or rotation on a station with a drive per axis")
      ->required()
      ->check(CLI::IsMember({"stage", "tilt", "rotation", "belt"}));
  auto* q = cmd->add_option("quantity", a.quantity, "A quantity of the device's register map, by name (tilt_position, speed_command, ...)");
  if (quantity_required) q->required();
}

}  // namespace

void add_modbus_command(CLI::App& app, const GlobalOptions&) {
  CLI::App* modbus = app.add_subcommand("modbus", "One quantity of a bench device by its register map name, in SI units (bring-up)");
  modbus->require_subcommand(1);

  auto ra = std::make_shared<QuantityArgs>();
  CLI::App* read = modbus->add_subcommand("read", "Read a quantity (or, without one, every quantity of the map, of all four Modbus tables); writes nothing");
  add_quantity_options(read, *ra, false);
  read->callback([ra] {
    with_bench(*ra, rig::SessionMode::kReadOnly, [&](rig::BenchSession& s, bool) {
      rig::MappedDevice d = s.device(ra->device);
      std::vector<std::string> names;
      if (ra->quantity) {
        rig::check_quantity_name(d.map(), *ra->quantity);
        names.push_back(*ra->quantity);
      } else {
        for (const auto& [name, q] : d.map().quantities()) names.push_back(name);
      }
      nlohmann::json j = nlohmann::json::array();
      for (const std::string& name : names) {
        const double v = d.read(name);
        ra->json ? j.push_back(quantity_json(ra->device, d.map().quantity(name), v)) : print_quantity(ra->device, d.map().quantity(name), v);
      }
      if (ra->json) fmt::print("{}\n", (ra->quantity ? j[0] : j).dump(2));
    });
  });

  auto wa = std::make_shared<QuantityArgs>();
  CLI::App* write = modbus->add_subcommand(
      "write", "Write a quantity in SI units and read it back; refused (exit 2, nothing sent) for a read-only quantity\n"
               "(an input register, a discrete input, or one the map makes read-only)\n"
               "and outside the station's soft limits (an axis's target, speed, acceleration; the belt's speed command)");
  add_quantity_options(write, *wa, true);
  add_wait_for_bench_option(write, wa->wait_for_bench_s);
  write->add_option("value", wa->value, "The value, in SI units (rad, rad/s, m/s, ...); 0 or 1 for a coil")->required();
  write->callback([wa] {
    with_bench(
        *wa, rig::SessionMode::kControl,
        [&](rig::BenchSession& s, bool) {
          rig::MappedDevice d = s.device(wa->device);
          d.write(*wa->quantity, wa->value);
          const double back = d.read(*wa->quantity);
          if (wa->json) {
            fmt::print("{}\n", quantity_json(wa->device, d.map().quantity(*wa->quantity), back).dump(2));
          } else {
            print_quantity(wa->device, d.map().quantity(*wa->quantity), back);
          }
        },
        [&](const rig::StationConfig& st) {
          const rig::RegisterMap map = rig::RegisterMap::load(st.device(wa->device).map);
          rig::check_quantity_write(st, wa->device, map, *wa->quantity, wa->value);
        });
  });
}

}  // namespace ldvrig::app
