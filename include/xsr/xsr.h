// xsr: smooth closed curves and surfaces from sparse, arbitrarily oriented cross sections.
//
//   xsr::Sections<3> s = xsr::read_sections<3>("input.json");
//   xsr::Result<3> r = xsr::reconstruct(s, xsr::Options{});
//   xsr::write_mesh("out.off", r.V, r.F);
//
// This header gives the one-call API: Sections, Options, reconstruct, Result, InputError and the
// readers and writers of sections and mesh files. Each stage of the method has its own header below it
// (sections/, partition/, field/, interpolate/, extract/, io/, eval/) for those who want them.
#pragma once
#include "xsr/core/error.h"
#include "xsr/io/mesh_io.h"
#include "xsr/io/sections_io.h"
#include "xsr/options.h"
#include "xsr/reconstruct.h"
#include "xsr/sections/sections.h"
