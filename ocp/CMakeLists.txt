# ocp/: multiple-shooting optimal control (IPOPT) and exoskeleton models.
bodytwin_library(bodytwin_ocp DEPS bodytwin_model PkgConfig::IPOPT)
