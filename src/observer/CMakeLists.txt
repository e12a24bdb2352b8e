# The online estimators (gain observer, Kalman filter) and the analysis they run at set-up.
semiactive_add_component(observer DEPENDS semiactive_model)
