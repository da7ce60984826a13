// The C3D parameter section: groups (negative id) and parameters (positive id)
// chained by 16-bit "offset to next" words (C3D User Guide, "The parameter section").
#include <algorithm>
#include <cctype>
#include <map>

#include "calib/detail/c3d_codec.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace bodytwin::calib::detail {
namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool valid_type(int t) { return t == -1 || t == 1 || t == 2 || t == 4; }

/// `n` bytes at `p` as UTF-8 (names and descriptions are 8-bit text).
std::string text_at(const unsigned char* p, std::size_t n) {
  return textio::to_utf8(std::string_view(reinterpret_cast<const char*>(p), n));
}

}  // namespace

ParameterSet parse_parameters(const unsigned char* data, std::size_t size, Processor proc, std::size_t base,
                              const std::string& where, std::vector<std::string>& warnings) {
  struct Pending {
    int group;
    Parameter p;
  };
  std::map<int, ParameterGroup> groups;  // by positive group id
  std::vector<int> group_order;
  std::vector<Pending> pending;
  auto note = [&](std::size_t at, const std::string& what) {
    warnings.push_back(where + ": parameter section at byte " + std::to_string(base + at) + ": " + what);
  };
  auto warn = [&](std::size_t at, const std::string& what) {
    note(at, what + "; keeping the parameters read before it");
  };

  std::size_t pos = 4;
  while (true) {
    if (pos + 2 > size) {
      warn(pos, "section ends without its terminating entry");
      break;
    }
    const int name_len_signed = static_cast<std::int8_t>(data[pos]);
    const int id = static_cast<std::int8_t>(data[pos + 1]);
    if (name_len_signed == 0 || id == 0) break;  // end of section
    const std::size_t name_len = static_cast<std::size_t>(std::abs(name_len_signed));
    const std::size_t offset_at = pos + 2 + name_len;
    if (offset_at + 2 > size) {
      warn(pos, "entry runs past the end of the section");
      break;
    }
    const std::string name = text_at(data + pos + 2, name_len);
    const std::size_t offset = load_u16(data + offset_at, proc);
    const std::size_t next = offset_at + offset;
    std::size_t body = offset_at + 2;
    bool ok = true;
    auto need = [&](std::size_t n) {
      if (body + n > size) ok = false;
      return ok;
    };
    if (id < 0) {
      ParameterGroup g;
      g.name = upper(name);
      g.id = -id;
      g.locked = name_len_signed < 0;
      if (need(1)) {
        const std::size_t dlen = data[body];
        ++body;
        if (need(dlen)) g.description = text_at(data + body, dlen);
        body += dlen;
      }
      if (groups.count(g.id)) {
        warn(pos, "group id " + std::to_string(g.id) + " defined twice (" + groups[g.id].name + ", " + g.name + ")");
      } else {
        groups[g.id] = g;
        group_order.push_back(g.id);
      }
    } else {
      Parameter p;
      p.name = upper(name);
      p.locked = name_len_signed < 0;
      if (need(2)) {
        const int type = static_cast<std::int8_t>(data[body]);
        const std::size_t ndims = data[body + 1];
        body += 2;
        if (!valid_type(type)) {
          warn(pos, "parameter " + p.name + " has data type " + std::to_string(type) + " (not -1, 1, 2 or 4)");
          break;
        }
        p.type = static_cast<Parameter::Type>(type);
        if (need(ndims)) {
          for (std::size_t d = 0; d < ndims; ++d) p.dims.push_back(data[body + d]);
          body += ndims;
          const std::size_t count = p.count();  // <= 255^7 in theory; bounded below by `need`
          const std::size_t elem = static_cast<std::size_t>(std::abs(type));
          if (count <= size && need(count * elem)) {
            if (p.type == Parameter::Type::Char) {
              p.chars.assign(reinterpret_cast<const char*>(data + body), count);
            } else {
              p.numbers.resize(count);
              for (std::size_t i = 0; i < count; ++i) {
                const unsigned char* q = data + body + i * elem;
                p.numbers[i] = type == 1   ? static_cast<double>(static_cast<std::int8_t>(q[0]))
                               : type == 2 ? static_cast<double>(load_i16(q, proc))
                                           : static_cast<double>(load_f32(q, proc));
              }
            }
            body += count * elem;
            if (need(1)) {
              const std::size_t dlen = data[body];
              ++body;
              if (need(dlen)) p.description = text_at(data + body, dlen);
              body += dlen;
            }
          } else {
            ok = false;
          }
        }
      }
      if (!ok) {
        warn(pos, "parameter " + p.name + " runs past the end of the section");
        break;
      }
      pending.push_back({id, std::move(p)});
    }
    if (!ok) {
      warn(pos, "entry " + name + " runs past the end of the section");
      break;
    }
    if (offset == 0) break;  // the last entry says so with a zero offset
    if (next < body && next > pos + 1 && id > 0) {
      // The entry overlaps its successor (BTK's badParameterOffset.c3d): trust the offset
      // chain and keep only what fits before it.
      Parameter& p = pending.back().p;
      const std::size_t elem = static_cast<std::size_t>(std::abs(static_cast<int>(p.type)));
      const std::size_t data_at = offset_at + 2 + 2 + p.dims.size();
      if (next < data_at + p.count() * elem) {
        const std::size_t fit = next > data_at ? (next - data_at) / elem : 0;
        const std::size_t last = p.dims.empty() ? 1 : static_cast<std::size_t>(std::max(p.dims.back(), 1));
        const std::size_t inner = p.count() / last;
        const std::size_t keep = inner > 0 ? std::min(fit / inner, last) : 0;
        note(pos, "parameter " + p.name + " declares " + std::to_string(p.count()) +
                      " values but its successor starts after " + std::to_string(fit) + "; keeping " +
                      std::to_string(keep * inner));
        if (p.dims.empty()) p.dims = {0};
        p.dims.back() = static_cast<int>(keep);
        if (p.type == Parameter::Type::Char)
          p.chars.resize(p.count());
        else
          p.numbers.resize(p.count());
      }
      p.description.clear();
    }
    if (next <= pos + 1 || next > size) {
      // Some writers leave a stale offset in the last entry (c3d.org sample02 SGI files):
      // a terminator right after the entry ends the section as intended.
      if (body >= size || data[body] == 0) break;
      warn(offset_at, "entry " + upper(name) + " points to its successor at byte " + std::to_string(base + next) +
                          ", outside the section");
      break;
    }
    pos = next;
  }

  for (auto& pp : pending) {
    if (!groups.count(pp.group)) {
      warnings.push_back(where + ": parameter " + pp.p.name + " belongs to undeclared group " +
                         std::to_string(pp.group) + "; kept in group GROUP" + std::to_string(pp.group));
      groups[pp.group] = ParameterGroup{"GROUP" + std::to_string(pp.group), "", pp.group, false, {}};
      group_order.push_back(pp.group);
    }
    groups[pp.group].parameters.push_back(std::move(pp.p));
  }
  ParameterSet set;
  for (int id : group_order) set.groups.push_back(std::move(groups[id]));
  return set;
}

std::string encode_parameters(const ParameterSet& params) {
  std::string out(4, '\0');
  out[0] = 1;
  out[1] = 0x50;
  out[3] = static_cast<char>(Processor::Intel);
  auto put_u16 = [&](std::size_t at, std::size_t v) {
    out[at] = static_cast<char>(v & 0xFF);
    out[at + 1] = static_cast<char>((v >> 8) & 0xFF);
  };
  auto put_name = [&](const std::string& name, bool locked, int id) {
    if (name.empty() || name.size() > 127)
      throw InputError("C3D parameter name '" + name + "' must have 1..127 characters");
    out += static_cast<char>(locked ? -static_cast<int>(name.size()) : static_cast<int>(name.size()));
    out += static_cast<char>(static_cast<std::int8_t>(id));
    out += upper(name);
    const std::size_t offset_at = out.size();
    out += std::string(2, '\0');
    return offset_at;
  };
  auto put_desc = [&](const std::string& d) {
    const std::string s = d.substr(0, 255);
    out += static_cast<char>(static_cast<unsigned char>(s.size()));
    out += s;
  };
  std::size_t last_offset_at = 0;
  auto close_entry = [&](std::size_t offset_at) {
    const std::size_t delta = out.size() - offset_at;
    if (delta > 0xFFFF) throw InputError("C3D parameter too large for its 16-bit offset (over 65535 bytes)");
    put_u16(offset_at, delta);
    last_offset_at = offset_at;
  };
  for (const auto& g : params.groups) {
    if (g.id < 1 || g.id > 127)
      throw InputError("C3D group " + g.name + " has id " + std::to_string(g.id) + " (1..127)");
    const std::size_t at = put_name(g.name, g.locked, -g.id);
    put_desc(g.description);
    close_entry(at);
  }
  for (const auto& g : params.groups) {
    for (const auto& p : g.parameters) {
      const std::size_t at = put_name(p.name, p.locked, g.id);
      out += static_cast<char>(static_cast<std::int8_t>(p.type));
      if (p.dims.size() > 7) throw InputError("C3D parameter " + g.name + ":" + p.name + " has more than 7 dimensions");
      out += static_cast<char>(p.dims.size());
      for (int d : p.dims) {
        if (d < 0 || d > 255)
          throw InputError("C3D parameter " + g.name + ":" + p.name + " has a dimension of " + std::to_string(d) +
                           " (0..255); split it (e.g. LABELS2)");
        out += static_cast<char>(d);
      }
      const std::size_t count = p.count();
      if (p.type == Parameter::Type::Char) {
        std::string c = p.chars.substr(0, count);
        c.resize(count, ' ');
        out += c;
      } else {
        for (std::size_t i = 0; i < count; ++i) {
          const double v = p.number(i);
          unsigned char b[4];
          if (p.type == Parameter::Type::Byte) {
            out += static_cast<char>(static_cast<std::int8_t>(v));
          } else if (p.type == Parameter::Type::Int16) {
            store_i16(b, static_cast<std::int16_t>(static_cast<long>(v)));
            out.append(reinterpret_cast<char*>(b), 2);
          } else {
            store_f32(b, to_float(v));
            out.append(reinterpret_cast<char*>(b), 4);
          }
        }
      }
      put_desc(p.description);
      close_entry(at);
    }
  }
  if (last_offset_at) put_u16(last_offset_at, 0);
  out += std::string(2, '\0');  // a zero-length name also ends the section for readers that ignore offsets
  const std::size_t blocks = (out.size() + 511) / 512;
  if (blocks > 255) throw InputError("C3D parameter section needs more than 255 blocks");
  out.resize(blocks * 512, '\0');
  out[2] = static_cast<char>(blocks);
  return out;
}

}  // namespace bodytwin::calib::detail
