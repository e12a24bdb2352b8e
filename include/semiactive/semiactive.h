/* semiactive.h: the C interface of the semi-active suspension controller, for ECU code, Simulink
 * S-functions and FMI wrappers. C99, no C++ type in it; every function is noexcept on the C++ side.
 *
 * A controller is the estimator (an observer of the state and the road from the eight measurements)
 * followed by the control law, called every Ts:
 *
 *   semiactive_controller* c = NULL;
 *   if (semiactive_create("sedan.toml", settings_text, "lpv-mpc", &c) != SEMIACTIVE_OK) {
 *     fprintf(stderr, "%s\n", semiactive_last_error());
 *   }
 *   for (;;) {  read y[8] at t, then:
 *     semiactive_step(c, y, t, damping);          damping[4] [N s/m] to the valves
 *   }
 *   semiactive_destroy(c);
 *
 * Creation reads files and allocates; semiactive_step, semiactive_step_measured, semiactive_set_speed,
 * semiactive_get_estimate, semiactive_get_status and semiactive_get_info do not allocate, throw, lock or
 * block. A step on a valid handle always leaves a finite damping in [c_min, c_max] in damping_out (the
 * nominal damping when it fails; zeros when the handle itself is NULL).
 * A handle may be used by one thread at a time. Corners are ordered fl, fr, rl, rr everywhere; units SI.
 */
#ifndef SEMIACTIVE_SEMIACTIVE_H
#define SEMIACTIVE_SEMIACTIVE_H

#ifdef __cplusplus
extern "C" {
#endif

/** Version of this interface: changes when a declaration below changes. */
#define SEMIACTIVE_API_VERSION 2

#define SEMIACTIVE_MEASUREMENTS 8 /**< y: 4 corner body accelerations [m/s^2] + 4 positions [m] */
#define SEMIACTIVE_CORNERS 4
#define SEMIACTIVE_STATES 14 /**< x = [z_s, roll, pitch, 4 unsprung heights, their 7 rates] */

typedef enum semiactive_status {
  SEMIACTIVE_OK = 0,
  SEMIACTIVE_INVALID_ARGUMENT = 1,    /**< a null pointer, or a value outside its range */
  SEMIACTIVE_CONFIGURATION_ERROR = 2, /**< a file or setting that cannot be used (see the error text) */
  SEMIACTIVE_INTERNAL_ERROR = 3,      /**< should not happen: out of memory, a failing reset */
  SEMIACTIVE_FALLBACK = 4 /**< the step ran but fell back: damping_out holds a safe command (the nominal
                             damping, or the law's own), semiactive_get_status says why; not an error */
} semiactive_status;

/** Why a step fell back (bits of semiactive_step_status.fallback_reasons; several can hold at once). */
#define SEMIACTIVE_FALLBACK_MEASUREMENT                               \
  1u /**< a channel missing (NaN) or beyond the car's range: not used \
      */
#define SEMIACTIVE_FALLBACK_ESTIMATOR \
  2u                                  /**< the estimate could not be corrected, or diverged and was reset */
#define SEMIACTIVE_FALLBACK_SOLVER 4u /**< the law could not compute (solver) and gave its safe command */

/** Which sensors y holds (the measurement set): the slides' 4 accelerations + 4 unsprung displacements,
 *  or a production car's 4 accelerations + 4 suspension deflections (height sensors). */
typedef enum semiactive_measurements {
  SEMIACTIVE_MEASUREMENTS_SLIDES = 0,
  SEMIACTIVE_MEASUREMENTS_PRODUCTION = 1
} semiactive_measurements;

/** The estimator: the time-varying Kalman filter, or the extended observer with a fixed or scheduled gain. */
typedef enum semiactive_observer {
  SEMIACTIVE_OBSERVER_KALMAN = 0,
  SEMIACTIVE_OBSERVER_GAIN = 1
} semiactive_observer;

/** Everything semiactive_create_from_config needs; semiactive_default_config fills the defaults. */
typedef struct semiactive_config {
  const char* vehicle_file;             /**< vehicle parameters (TOML, data/vehicles/) */
  const char* controller;               /**< law name, e.g. "lpv-mpc", "skyhook", "passive" */
  double ts;                            /**< control period [s], default 0.005 */
  semiactive_measurements measurements; /**< default SLIDES */
  semiactive_observer observer;         /**< default KALMAN */
  const char*
      observer_gain_file;    /**< OBSERVER_GAIN: gain file (JSON); NULL: a shipped gain or designed now */
  double acceleration_noise; /**< sensor noise the estimator assumes [m/s^2]; 0: the design default */
  double position_noise;     /**< [m]; 0: the design default */
  double speed_mps;          /**< vehicle speed at the start [m/s]; 0: unknown (semiactive_set_speed) */
  const char* controller_settings; /**< TOML text of the law's settings (keys of [controllers.<name>]); NULL:
                                      defaults */
} semiactive_config;

/** What the estimator believes after the last step. */
typedef struct semiactive_estimate {
  double state[SEMIACTIVE_STATES]; /**< x_hat [m, rad, m/s, rad/s] */
  double road[SEMIACTIVE_CORNERS]; /**< road height under each wheel [m] */
  int measurement_used;            /**< 0 when the last measurement could not be used (NaN in it) */
} semiactive_estimate;

/** How the last step went, and the counts since create or reset. */
typedef struct semiactive_step_status {
  int fallback;              /**< 1: the step fell back to a safe command (it returned SEMIACTIVE_FALLBACK) */
  unsigned fallback_reasons; /**< SEMIACTIVE_FALLBACK_* bits of the last step, 0 when it did not fall back */
  int rejected_channels;     /**< measurement channels of the last step not used (missing or implausible) */
  int estimator_reset;       /**< 1: the divergence test reset the estimate in the last step */
  int solver_iterations;     /**< Newton steps of the last solve (0 for laws without a solver) */
  long steps;                /**< steps since create or reset */
  long fallback_steps;       /**< of which fell back, for any reason */
  long measurement_fallbacks; /**< of which a measurement was missing or beyond the car's range */
  long estimator_fallbacks;   /**< of which the estimator (not corrected for another reason, or reset) */
  long solver_fallbacks;      /**< of which the law */
  long missing_channels;      /**< measurement channels that were NaN or infinite */
  long implausible_channels;  /**< finite measurement channels beyond the car's range */
  long estimator_resets;      /**< resets of the estimate by the divergence test */
  long clamped_corners;       /**< command corners outside [c_min, c_max] or not finite, clamped */
} semiactive_step_status;

/** Fixed facts of a controller. */
typedef struct semiactive_info {
  double ts;                                  /**< control period [s] */
  double c_min, c_max;                        /**< damping range [N s/m] */
  double nominal_damping[SEMIACTIVE_CORNERS]; /**< the watchdog's damping [N s/m] */
  semiactive_measurements measurements;
} semiactive_info;

typedef struct semiactive_controller semiactive_controller;

/** The text of the last failing call of this thread ("" when none has failed). Never NULL. */
const char* semiactive_last_error(void);

void semiactive_default_config(semiactive_config* config);

/** From a vehicle file and a settings text in the scenario format (docs/realtime.md): the tables
 *  [control] (ts, measurements, estimation = "observer", observer, observer_gain, kalman_*;
 *  [control.er_damper] c0, k0, fc, c1, k1, reference_rate when the car's dampers are ER dampers: the filter
 *  and the laws model their force law), [observer], [sensors] (the noise levels the estimator assumes) and
 *  [controllers.<controller>], and the key
 *  speed_kmh (the vehicle speed at the start; absent: unknown); NULL or "": defaults. Any other table or
 *  key (a simulator's [plant], [[road]], a sensor's bias) is an error naming it. The laws are the real-time
 *  ones (optimal-mpc, solved by IPOPT offline, is not among them). *out is NULL on failure. */
semiactive_status semiactive_create(const char* vehicle_file, const char* settings_toml,
                                    const char* controller, semiactive_controller** out);
semiactive_status semiactive_create_from_config(const semiactive_config* config, semiactive_controller** out);

/** One period: y = measurement[8] sampled at `time` [s]; damping_out[4] [N s/m] to apply now. The damping
 *  in force over the last period is taken as the last command. The period an ECU runs, the simulator's
 *  own: each measurement checked against the car's range (a body acceleration beyond 20 g, a position
 *  beyond four times the suspension travel, or a NaN, is not used), the estimator behind a divergence
 *  test that resets it, the law, the nominal damping while the estimate could not be corrected or was just
 *  reset, the clamp onto [c_min, c_max]. Returns SEMIACTIVE_OK, or SEMIACTIVE_FALLBACK when the command is
 *  a safe one (semiactive_get_status: why). */
semiactive_status semiactive_step(semiactive_controller* c, const double measurement[SEMIACTIVE_MEASUREMENTS],
                                  double time, double damping_out[SEMIACTIVE_CORNERS]);
/** The same with the damping in force measured (damping_in_force[4] [N s/m]; a NaN entry: the last command).
 */
semiactive_status semiactive_step_measured(semiactive_controller* c,
                                           const double measurement[SEMIACTIVE_MEASUREMENTS],
                                           const double damping_in_force[SEMIACTIVE_CORNERS], double time,
                                           double damping_out[SEMIACTIVE_CORNERS]);
/** The vehicle speed [m/s] the law uses from the next step on (0: unknown; laws that preview the road at
 *  the rear wheels from the front ones need it). No allocation; a negative or non-finite speed fails. */
semiactive_status semiactive_set_speed(semiactive_controller* c, double speed_mps);
/** Back to the start: the car at rest on a level road, the law's memory cleared, nominal damping. */
semiactive_status semiactive_reset(semiactive_controller* c);
semiactive_status semiactive_get_estimate(const semiactive_controller* c, semiactive_estimate* out);
semiactive_status semiactive_get_status(const semiactive_controller* c, semiactive_step_status* out);
semiactive_status semiactive_get_info(const semiactive_controller* c, semiactive_info* out);
/** NULL is allowed. */
void semiactive_destroy(semiactive_controller* c);

#ifdef __cplusplus
}
#endif

#endif /* SEMIACTIVE_SEMIACTIVE_H */
