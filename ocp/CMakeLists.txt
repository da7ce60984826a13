# ocp/: the multiple-shooting optimal-control engine (IPOPT); it knows no task or device.
bodytwin_library(bodytwin_ocp DEPS bodytwin_model PkgConfig::IPOPT)
