// certify/arb_compat.hpp: the one place that includes Arb's C headers.
//
// Contract: after this header, the Arb types and functions (arb_t, arf_t, mag_t, arb_poly_t,
// arb_init/arb_clear, ...) are declared, whether Arb is the separate library of the FLINT 2
// era (headers <arb.h>, ...; library libflint-arb or libarb) or part of FLINT >= 3 (headers
// <flint/arb.h>, ...). The choice is not made here: cmake/FindArb.cmake detects the layout
// and Arb::Arb sets ALGVOR_ARB_IN_FLINT to 1 or 0 for every target that links it. Include
// this header instead of any Arb header directly; FLINT's own headers (<flint/fmpq.h>, ...)
// have the same spelling in both layouts and are included directly where needed.
#pragma once

#ifndef ALGVOR_ARB_IN_FLINT
#error "ALGVOR_ARB_IN_FLINT is not defined: link the target against Arb::Arb (cmake/FindArb.cmake)"
#endif

#if ALGVOR_ARB_IN_FLINT
#include <flint/acb.h>
#include <flint/arb.h>
#include <flint/arb_fmpz_poly.h>
#include <flint/arb_poly.h>
#include <flint/arf.h>
#include <flint/mag.h>
#else
#include <acb.h>
#include <arb.h>
#include <arb_fmpz_poly.h>
#include <arb_poly.h>
#include <arf.h>
#include <mag.h>
#endif
