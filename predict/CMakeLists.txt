# predict/: the predictive tasks (lifting, walking, tracking) and their studies, built on the engine and the devices.
bodytwin_library(bodytwin_predict DEPS bodytwin_devices bodytwin_ocp bodytwin_model)
