// The report's JavaScript, embedded into the program at build time with the
// assembler's .incbin (the files are committed under apps/report_assets/, so
// a fresh clone builds offline; apps/pipeline/CMakeLists.txt makes this file
// recompile when they change).
#include <string>

#include "apps/pipeline/report.hpp"

#define BT_INCBIN(sym, file)                                                                                  \
  asm(".section .rodata\n.balign 16\n.global " #sym "\n" #sym ":\n.incbin \"" BODYTWIN_REPORT_ASSETS "/" file \
      "\"\n.global " #sym "_end\n" #sym "_end:\n.byte 0\n.previous\n")

BT_INCBIN(bodytwin_three_bundle, "three-urdf.min.js");
BT_INCBIN(bodytwin_viewer, "viewer.js");

extern "C" const char bodytwin_three_bundle[], bodytwin_three_bundle_end[];
extern "C" const char bodytwin_viewer[], bodytwin_viewer_end[];

namespace bodytwin::pipeline {

const std::string& three_bundle_js() {
  static const std::string s(bodytwin_three_bundle, bodytwin_three_bundle_end);
  return s;
}

const std::string& viewer_js() {
  static const std::string s(bodytwin_viewer, bodytwin_viewer_end);
  return s;
}

}  // namespace bodytwin::pipeline
