# The UDP link of an ECU, above the control unit: the socket and the clock both ends pace with, and the
# ECU's server loop that answers the bench's measurement packets (ecu/packet.hpp) with the unit's commands.
semiactive_add_component(ecu_link DEPENDS semiactive_ecu)
