# The real-time control unit (estimator, then law), the measurements' check and the link's packets and
# fingerprint (bytes only: the socket and the server loop are ecu_link's): the real-time core's types only.
semiactive_add_component(ecu DEPENDS semiactive_model semiactive_observer semiactive_control)
