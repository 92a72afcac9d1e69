/* sabot.h: the umbrella header of the sabot library: the trajectory kernel (design, geometry,
 * gas dynamics, loads, runs and their outputs) and the layers above it (objectives, the
 * optimizer, campaigns, design comparison, robust design, plots). Link sabot::sabot_kernel for the
 * first group alone, sabot::sabot for the optimizer and campaigns, sabot::sabot_plot for the
 * figures. */
#ifndef SB_SABOT_H
#define SB_SABOT_H

#include "version.h"
#include "status.h"
#include "units.h"
#include "gasdyn.h"
#include "design.h"
#include "geometry.h"
#include "aero.h"
#include "kernel.h"
#include "output.h"
#include "objective.h"
#include "optimizer.h"
#include "campaign.h"
#include "compare.h"
#include "robust.h"
#include "plot.h"
#ifdef __cplusplus
extern "C" {
#endif

#ifdef __cplusplus
}
#endif

#endif
