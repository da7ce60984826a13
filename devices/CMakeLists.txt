# devices/: the exoskeleton catalogue (parts, devices built from descriptions), above the OCP engine.
bodytwin_library(bodytwin_devices DEPS bodytwin_ocp)
