#pragma once
/// @file
/// Monte Carlo localization with the 8 front sonars of a P3-DX (Thrun, Burgard, Fox,
/// "Probabilistic Robotics", 2005, table 8.2; Dellaert, Fox, Burgard, Thrun 1999): the odometry
/// motion model (motion_model.hpp), a sonar likelihood field (likelihood_field.hpp) with a cone
/// of rays per beam, low-variance resampling when the effective sample size drops, optional
/// KLD-sampling of the particle count (Fox 2003). Updates only after the robot moved
/// (AMCL update_min_d / update_min_a) so that a standing robot does not collapse its set.

#include <array>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <boost/random/normal_distribution.hpp>

#include "p3dx/geometry/pose2.hpp"
#include "p3dx/localization/background_job.hpp"
#include "p3dx/localization/likelihood_field.hpp"
#include "p3dx/localization/localizer.hpp"
#include "p3dx/localization/motion_model.hpp"
#include "p3dx/map/occupancy_grid.hpp"

namespace p3dx::localization {

/// Parameters of the particle filter. Defaults tuned for the P3-DX's 8 front sonars in 1.6-2 m
/// corridors with the simulator's `field` odometry error (see the README, "Localization").
struct McLParams {
  int num_particles = 500;  ///< fixed particle count (when kld is off); also the initial count

  // Initial distribution around the initial pose (Gaussian), m, m, rad.
  double init_std_x = 0.10;
  double init_std_y = 0.10;
  double init_std_theta = 0.05;

  MotionNoise motion;          ///< odometry motion model noise (AMCL alpha1..4)
  double update_min_d = 0.05;  ///< m of odometry translation before a filter update
  double update_min_a = 5.0 * geometry::kPi / 180.0;  ///< rad of rotation before an update

  // Sonar measurement model: p = z_hit * max_ray N(d; sigma_hit) + z_rand / sonar_max_range.
  // The max-range term is the same for every particle, so no-echo readings carry no
  // information and are skipped (equivalent, cheaper).
  LikelihoodFieldParams field;  ///< sigma_hit, max_dist
  double z_hit = 0.7;
  double z_rand = 0.3;
  double sonar_max_range = 5.0;   ///< m, the robot's no-echo value
  double max_usable_range = 4.5;  ///< m, readings at or beyond are treated as no echo
  double min_range = 0.1;         ///< m, readings below are ignored (ringing, own body)
  double cone_half_angle = 12.5 * geometry::kPi / 180.0;  ///< rad, sonar cone half-width
  int cone_rays = 5;  ///< rays across the cone (odd; 1 = the axis only)
  /// Specular reflection: a ray whose end point lies on a wall met at an incidence (angle to
  /// the wall normal) beyond max_incidence would not have echoed; its hit likelihood is scaled
  /// by specular_weight. 1 disables the model.
  double max_incidence = 60.0 * geometry::kPi / 180.0;
  double specular_weight = 0.1;
  /// The echo is the NEAREST one in the cone: a ray whose end point lies behind a wall it
  /// would have echoed from (non-grazing, more than through_margin behind it) means the
  /// reading should have been shorter; the beam's likelihood is scaled by through_wall_weight.
  /// 1 disables the check.
  double through_wall_weight = 0.2;
  double through_margin = 0.1;   ///< m
  double max_reading_age = 0.5;  ///< s, older readings are ignored
  int max_beams = 8;             ///< beams used per update at most (subsampled evenly)
  /// Exponent on each beam's likelihood (< 1 tempers the correlated, weak sonar evidence).
  double beam_exponent = 0.5;
  /// Weight factor of a particle whose cell is not free (inside a wall or outside the map).
  double non_free_weight = 0.05;

  // Beam skipping (ROS AMCL's do_beamskip): a reading that almost no particle explains is an
  // unexpected obstacle (a person, unmapped clutter, a cross-talk or multipath echo) and is
  // left out for every particle instead of pulling the set towards poses where some wall
  // happens to lie at that range (docs/localization.md, "Readings the map cannot explain").
  bool beam_skip = true;
  /// m: a particle explains a beam when some ray of its cone ends within this of a reflector
  /// (and is not a specular or through-wall miss).
  double beam_skip_distance = 0.25;
  /// A beam is skipped when the particles explaining it hold less than this weight fraction.
  double beam_skip_threshold = 0.3;
  /// When more than this fraction of an update's beams would be skipped, none is: the set
  /// itself is probably wrong and needs the evidence.
  double beam_skip_error_threshold = 0.9;

  /// Resample when n_eff < resample_threshold * particle count.
  double resample_threshold = 0.5;

  // Health and recovery (docs/localization.md, "Health and recovery").
  /// Augmented MCL (Thrun, Burgard, Fox 2005, table 8.3; ROS AMCL recovery_alpha_slow /
  /// recovery_alpha_fast): slow and fast exponential averages of the beam likelihood; when
  /// w_fast falls below recovery_ratio * w_slow the set is resampled and a fraction
  /// max(0, 1 - w_fast / (recovery_ratio * w_slow)) of it replaced by recovery particles.
  /// 0 < alpha_slow < alpha_fast <= 1; both 0: no recovery (the default, as in AMCL; health()
  /// still follows the averages, with 0.001 and 0.1).
  double recovery_alpha_slow = 0.0;
  double recovery_alpha_fast = 0.0;
  /// (0, 1]; 1 is AMCL's rule. On the scan-built maps w_fast / w_slow dips to 0.64 in runs that
  /// go well: AMCL's rule would then replace a third of a good set.
  double recovery_ratio = 0.5;
  /// While lost (the confidence of the previous update) at least this fraction of the set is
  /// replaced at every update (global localization converges through it).
  double lost_injection = 0.1;
  /// Each recovery particle is the most likely of this many random free poses against the
  /// update's readings (sensor resetting, Lenser and Veloso 2000); 1: uniform (AMCL).
  int recovery_candidates = 8;
  /// Weight of a recovery particle relative to a resampled one: it must explain the readings
  /// that much better, over the next updates, than the belief it joins before it counts
  /// (a cheap stand-in for the prior density of mixture MCL, Thrun, Fox, Burgard, Dellaert 2001).
  double recovery_weight = 0.1;
  /// Recovery particles are drawn near the estimate (position N(estimate, recovery_local_std),
  /// heading N(estimate, recovery_local_std_theta)) with this probability, else anywhere in the
  /// free space: a robot pushed or carried a few metres is found sooner nearby, one carried
  /// anywhere only by the global draws.
  double recovery_local_fraction = 0.5;
  double recovery_local_std = 3.0;                                 ///< m
  double recovery_local_std_theta = 45.0 * geometry::kPi / 180.0;  ///< rad
  /// m: recovery and global particles lie in free cells at least this far from a reflector.
  double recovery_clearance = 0.2;
  /// Particles of resetGlobal(), spread over the free space (>= num_particles; the set shrinks
  /// back to num_particles at the first resampling that finds the filter localized).
  int global_particles = 2000;
  /// m: the estimate is the weighted mean of the particles within this of the set's heaviest
  /// place (mean shift from the heaviest particle and from the last estimate, the heavier
  /// cluster wins), so that scattered recovery particles do not pull it across the map.
  double cluster_radius = 1.0;
  /// The estimate moves to another cluster only when it holds this many times the weight of
  /// the cluster around the last estimate (>= 1; hysteresis against flicker between places).
  double cluster_switch = 2.0;
  ConfidenceParams confidence;  ///< where uncertain and lost start

  // Relocalization sweep (startSweep(); docs/localization.md, "Relocalization sweep"): the
  // robot turns on the spot, the readings of the turn are kept in the odometry frame, and once
  // it turned sweep_turn the poses of a wide region are scored against all of them at once (a
  // coarse grid on a widened field, the best refined on the full sonar model).
  /// rad of odometry rotation to gather over: the 8 front sonars span 180 deg plus their
  /// cones, so a little over half a turn hears all round (and the odometry's rotation error
  /// smears a longer turn).
  double sweep_turn = 200.0 * geometry::kPi / 180.0;
  /// m: candidate positions within this of the estimate when the sweep started (a robot
  /// pushed or carried along a corridor); <= 0: the whole map (global).
  double sweep_radius = 10.0;
  double sweep_step = 0.1;                                  ///< m, coarse candidate spacing
  double sweep_heading_step = 5.0 * geometry::kPi / 180.0;  ///< rad, coarse heading spacing
  /// m: std of the coarse score's hit Gaussian (wider than sigma_hit: the grid is coarse).
  double sweep_sigma = 0.15;
  int sweep_readings = 120;  ///< readings scored at most (evenly subsampled)
  int sweep_refine = 24;     ///< best coarse candidates refined on the full model
  /// Hypotheses kept after a sweep at most, and how unlikely (tempered likelihood relative to
  /// the best) one may be.
  int sweep_modes = 12;
  double sweep_min_weight = 1e-3;
  /// Particles of the belief after a sweep: around each hypothesis with these stds.
  double sweep_std_xy = 0.08;                            ///< m
  double sweep_std_theta = 3.0 * geometry::kPi / 180.0;  ///< rad

  // Path check (docs/localization.md, "Path check"): a robot carried or pushed somewhere that
  // looks like where the belief is (a corridor of repeated offices) still fits the readings of
  // the moment, but not those of the last metres. Every path_check_every of odometry travel the
  // readings of the last path_window (kept in the odometry frame) are scored with the sweep's
  // search over the poses within path_radius of the estimate (the robot's centre on the path
  // back must lie in free space); when the best pose 0.5 m or 20 deg away from the belief
  // explains them path_margin (tempered log-likelihood) better than the belief, the belief is
  // re-initialised on the hypotheses the search found, as after a sweep. The belief is scored at
  // every check, the search runs only when it fits the window worse than it did (path_drop) or
  // every path_search_every. Readings an unmapped obstacle would give are left out
  // (path_unmapped).
  bool path_check = true;
  double path_window = 8.0;       ///< m of odometry travel whose readings are kept
  double path_min_window = 4.0;   ///< m: no check before the window holds this much travel
  double path_check_every = 2.0;  ///< m of odometry travel between checks
  /// Every check scores the belief on the window; the search (most of a check's cost) runs only
  /// when the belief's score fell path_drop (tempered log-likelihood of path_readings readings)
  /// below its best of the last path_drop_checks checks (the window fits the belief worse than
  /// it did: a kidnapping shows so at the first check after it, even when the readings of the
  /// moment fit), while the belief is new (fewer scores than that) or an alternative beat it at
  /// the last check, and at least every path_search_every (m of odometry travel, >=
  /// path_check_every).
  double path_search_every = 8.0;
  double path_drop = 10.0;
  int path_drop_checks = 4;
  double path_radius = 25.0;  ///< m around the estimate; <= 0: the whole map
  int path_readings = 200;    ///< readings scored at most (evenly over the window)
  int path_refine = 24;       ///< best distinct coarse candidates refined on the full model
  double path_margin = 8.0;   ///< tempered log-likelihood the alternative must win by
  /// Checks in a row the same alternative (carried on by the odometry, within 0.5 m and 20 deg)
  /// must win by path_margin before the belief is re-initialised (1: the first win): a window
  /// that fits a wrong place once (a scan-built map's clutter, a corridor's twin) seldom fits it
  /// again 2 m on, a real kidnapping's place does.
  int path_confirm = 2;
  /// m: the robot's centre at the path's past poses must be at least this far from a reflector
  /// for a candidate pose to be scored (loose: the odometry drifts over the window).
  double path_clearance = 0.1;
  /// Leave out of the path check the window's readings that end in free space, away from every
  /// reflector, at the belief (no cone ray within beam_skip_distance of one, none through a
  /// wall): what an unmapped obstacle (a box, a bench, a person) gives, an echo short of the
  /// map (the beam model's "unexpected object" term, Thrun, Burgard, Fox, Probabilistic
  /// Robotics, 6.3). Such an echo cannot lengthen a reading: readings through a wall at the
  /// belief stay, and they are a wrong belief's evidence. Without this a box closing a corridor
  /// fits a corridor's end elsewhere better than the true place (docs/localization.md).
  bool path_unmapped = true;
  /// s of input time (update()'s now_s) between a path check's launch and the update() that
  /// applies what it found: the check runs on a thread of the filter's own meanwhile, and that
  /// update() waits for it if it has not ended (Health::path_check_waits), so that the result
  /// does not depend on the threads' timing. Its hypotheses are carried on by the odometry since
  /// the launch. 0: the check runs inside the update that launches it (synchronous).
  double path_check_delay = 0.5;

  // KLD-sampling (Fox 2003) of the particle count at each resampling (AMCL pf_err, pf_z).
  bool kld = false;
  int min_particles = 200;
  int max_particles = 2000;
  double kld_epsilon = 0.02;
  double kld_z = 2.33;                                  ///< upper 0.99 quantile of N(0, 1)
  double kld_bin_xy = 0.10;                             ///< m
  double kld_bin_theta = 10.0 * geometry::kPi / 180.0;  ///< rad
};

/// Checks a parameter set. @throws std::invalid_argument naming the bad field and value.
void validate(const McLParams& params);

/// One hypothesis: a world pose and its normalised weight.
struct Particle {
  geometry::Pose2 pose;
  double weight = 0.0;
};

/// The particle filter. Not thread-safe (one thread calls update(); see LocalizationRunner).
/// update() does not allocate once the particle set has reached its largest size. The path
/// check runs on a thread the filter owns (McLParams::path_check_delay), reading only what it
/// was handed at its launch and the filter's fixed parts (field, map codes, parameters).
class ParticleFilter final : public Localizer {
 public:
  /// @param grid the map (the likelihood field is computed from it once, here).
  /// @param initial_world the world pose of the odometry frame's origin (the robot's pose when
  ///        the odometry reads (0, 0, 0)); the particles start around it.
  /// @param seed seed of the filter's own random generator (runs are deterministic for it).
  /// @throws std::invalid_argument for bad parameters or an empty map.
  ParticleFilter(const map::OccupancyGrid& grid, const McLParams& params,
                 const geometry::Pose2& initial_world, std::uint64_t seed);
  /// Waits for a path check still running (its result is dropped).
  ~ParticleFilter() override;
  /// Copies and moves wait for the source's path check first; the copy applies its result as
  /// the source would.
  ParticleFilter(const ParticleFilter&) = default;
  ParticleFilter& operator=(const ParticleFilter&) = default;
  ParticleFilter(ParticleFilter&&) = default;
  ParticleFilter& operator=(ParticleFilter&&) = default;

  void update(const geometry::Pose2& odom_pose, const SonarArray& sonar, double now_s) override;
  geometry::Pose2 estimate() const override { return geometry::compose(correction_, odom_); }
  geometry::Pose2 correction() const override { return correction_; }
  Spread spread() const override { return spread_; }
  Health health() const override { return health_; }
  /// reset() for a valid request (validReset()).
  bool resetTo(const geometry::Pose2& robot_world, double std_x, double std_y,
               double std_theta) override;
  /// Spreads global_particles uniformly over the free space (recovery_clearance from any
  /// reflector, any heading); the confidence becomes lost until the set converges. False when
  /// the map has no such free cell.
  bool resetGlobal() override;
  bool startSweep() override;
  std::uint64_t filterUpdates() const override { return filter_updates_; }
  std::string name() const override { return "mcl"; }
  std::size_t sampleParticles(ParticleSample* out, std::size_t capacity) const override;

  /// Re-initialises the particles around a world pose of the robot (at the current odometry
  /// pose) with the given standard deviations.
  void reset(const geometry::Pose2& robot_world, double std_x, double std_y, double std_theta);

  /// The current particle set (world poses, normalised weights).
  const std::vector<Particle>& particles() const { return particles_; }
  const McLParams& params() const { return params_; }
  const LikelihoodField& field() const { return field_; }
  /// The end points' pass: the widest vector path it may take (by default the CPU's widest).
  /// Every path gives the same bits; limiting it lets one machine compare them (a CI machine
  /// may have a narrower one than the machine the figures were measured on).
  enum class VectorPath : std::uint8_t { kTwoLanes, kAvx2, kAvx512 };
  void limitVectorPath(VectorPath widest) {
    path_job_.wait();  // a check running reads the flags
    if (widest < VectorPath::kAvx512) avx512_ = false;
    if (widest < VectorPath::kAvx2) avx2_ = false;
  }
  /// Number of resamplings done.
  std::uint64_t resamplings() const { return resamplings_; }
  /// Beams weighed and beams skipped (beam skipping) so far.
  std::uint64_t beamsUsed() const { return beams_used_; }
  std::uint64_t beamsSkipped() const { return beams_skipped_; }

  /// Log-likelihood (with beam_exponent) of the given beams for a robot at world pose `pose`.
  /// `beams` are sensor poses in the robot frame with their ranges. For tests and tools.
  struct Beam {
    geometry::Pose2 sensor_robot;  ///< sensor pose in the robot frame at the particle's pose
    double range = 0.0;            ///< m
  };
  double logLikelihood(const geometry::Pose2& pose, const std::vector<Beam>& beams) const;

 private:
  // A ray end point in the robot frame (m).
  struct RayPoint {
    double x = 0.0;  // end point
    double y = 0.0;
    double ux = 1.0;  // unit direction
    double uy = 0.0;
    double range = 0.0;  // the reading, m
  };
  // The motion model applied to every particle.
  void moveParticles(const OdometryDelta& delta);
  void collectBeams(const SonarArray& sonar, double now_s);
  geometry::Pose2 odomAt(double t) const;
  // Columns of ray points (robot frame): end points x, y (m) and unit directions ux, uy.
  struct RayColumns {
    const double* x = nullptr;
    const double* y = nullptr;
    const double* ux = nullptr;
    const double* uy = nullptr;
  };
  // The columns of n points, which beamProbabilities transforms several a vector.
  static void endPointColumns(const RayPoint* points, std::size_t n, double* xs, double* ys,
                              double* uxs, double* uys);
  // At grid pose g, for n points of `cols`: the end points' grid positions (eus, evs), the
  // rays' directions in cells per metre (dus, dvs) and the cells' indices
  // (LikelihoodField::indexAt, -1 outside).
  void endPointCells(const LikelihoodField::GridPose& g, const RayColumns& cols, std::size_t n,
                     double* eus, double* evs, double* dus, double* dvs, int* idxs) const;
  // Per beam of `points` (cone_rays consecutive points each; `cols` their endPointColumns, or
  // null to take them from the points), the mixture probability z_hit * hit + z_rand /
  // max_range into `p`, whether the particle explains it into `explained` and, when
  // `went_through` is not null, whether it went through a wall there into `went_through`.
  // Returns the number of beams.
  std::size_t beamProbabilities(const geometry::Pose2& pose, const std::vector<RayPoint>& points,
                                const RayColumns* cols, double* p, std::uint8_t* explained,
                                std::uint8_t* went_through = nullptr) const;
  // The same with the heading's cosine and sine given.
  std::size_t beamProbabilities(const geometry::Pose2& pose, double cos_theta, double sin_theta,
                                const std::vector<RayPoint>& points, const RayColumns* cols,
                                double* p, std::uint8_t* explained,
                                std::uint8_t* went_through) const;
  // beamProbabilities at grid pose g; kDefaultModel: the specular and through-wall terms on and
  // the margin beyond a cell's half diagonal.
  template <bool kDefaultModel>
  std::size_t beamsAt(const LikelihoodField::GridPose& g, const std::vector<RayPoint>& points,
                      const RayColumns* cols, double* p, std::uint8_t* explained,
                      std::uint8_t* went_through) const;
  // Log-likelihood of a pose from its beam probabilities, skipping the beams `skip` marks.
  double combine(const geometry::Pose2& pose, const double* p, std::size_t n_beams,
                 const std::uint8_t* skip) const;
  double pointsLogLikelihood(const geometry::Pose2& pose,
                             const std::vector<RayPoint>& points) const;
  void weigh();
  void updateTrend();
  double recoveryFraction() const;
  void resample(double recovery_fraction);
  geometry::Pose2 randomFreePose();
  geometry::Pose2 candidatePose();
  geometry::Pose2 recoveryPose();
  // The estimate and spread of the set; with the particles' heading cosines and sines when
  // they are at hand (weigh()'s), else computed.
  void computeEstimate(const double* cos_theta = nullptr, const double* sin_theta = nullptr);
  // A reading kept in the odometry frame (sweep, path window).
  struct KeptReading {
    geometry::Pose2 sensor_odom;  // sensor pose in the odometry frame when it fired
    double range = 0.0;
    double travel = 0.0;  // m of odometry travel at the time (path window)
  };
  struct Candidate {
    double score = 0.0;  // log-likelihood (tempered)
    geometry::Pose2 pose;
  };
  // The search at the end of a sweep; re-initialises the belief at what it finds.
  void finishSweep();
  // The path check (McLParams::path_check).
  void keepPathReadings(const int* sonars, int n, const SonarArray& sonar);
  // What the checks carry from one to the next.
  struct PathState {
    // The belief's scores at the last checks (per path_readings readings), newest last.
    std::vector<double> scores;
    // The alternative that won the last check(s), as a world <- odometry transform (the
    // odometry carries it on to the next check), and how many checks in a row it won (0: none
    // pending).
    geometry::Pose2 pending;
    int wins = 0;
    double last_search_travel = -1e300;  // travel at the last check that searched
  };
  // A check's inputs: what it reads of the filter, copied at its launch.
  struct PathCheckInput {
    geometry::Pose2 belief;  // the estimate at the launch's update
    geometry::Pose2 odom;    // the odometry then
    double travel = 0.0;
    std::vector<KeptReading> window;                        // the window's readings
    std::vector<std::pair<geometry::Pose2, double>> poses;  // path_poses_
    PathState state;
  };
  // What it found: the path state after it, the health figures it sets, and the hypotheses to
  // re-initialise the belief on (world poses at the launch's odometry).
  struct PathCheckOutcome {
    PathState state;
    bool checked = false;  // counted (Health::path_checks)
    bool searched = false;
    bool has_unmapped = false;
    double unmapped = 0.0;
    bool has_margin = false;
    double margin = 0.0;
    bool relocalize = false;
    std::vector<Candidate> ranked;
  };
  // A check's own working memory (on its thread).
  struct PathScratch {
    std::vector<KeptReading> mapped;  // the readings it scores
    std::vector<double> p;            // mappedWindow()'s
    std::vector<std::uint8_t> ok, through;
    std::vector<RayPoint> points;  // refine()'s
    std::vector<RayPoint> axis;    // the coarse search's
  };
  // Launches a check (copies its inputs; synchronous: runs and applies it).
  void checkPath(double now_s);
  // The check itself: reads `in` and the filter's fixed parts only (it may run on path_job_'s
  // thread beside update()).
  void runPathCheck(const PathCheckInput& in, PathScratch& scratch, PathCheckOutcome& out) const;
  // Waits for the check launched last and applies what it found.
  void finishPathCheck();
  void applyPathCheck();
  // The window's readings into scratch.mapped, without those that end in free space away from
  // every reflector at `in.belief` (McLParams::path_unmapped). Returns the share left out (< 0:
  // nothing was asked).
  double mappedWindow(const PathCheckInput& in, PathScratch& scratch) const;
  // The robot's centre may stand at `pose`: free, path_clearance from a reflector.
  bool standable(const geometry::Pose2& pose) const;
  // Readings [begin, end) of `from` as ray points in the robot frame at odometry pose `odom`
  // (at most `keep`, evenly; all cone rays, or the axis only).
  void readingPoints(const std::vector<KeptReading>& from, std::size_t begin, std::size_t keep,
                     bool cone, const geometry::Pose2& odom, std::vector<RayPoint>& out) const;
  // readingPoints, coarseSearch, rank, refine, standable (and what they call) run on the path
  // check's thread beside update() (and finishSweep() on the update's): they must read only the
  // filter's fixed parts (field, codes, free cells, parameters) and their arguments, and keep
  // their working memory local or in PathScratch, never in a member.
  // The coarse search (docs/localization.md, "Relocalization sweep"): the best distinct poses
  // (sweep_refine at most) for the axis end points `axis` at positions every `step` (m) within
  // `radius` of `center` (<= 0: everywhere). A reading's hit Gaussian is widened by its lever arm
  // times `heading_tolerance` (rad; the heading grid's error over a long window). A candidate whose
  // robot would have stood within path_clearance of a reflector at one of `past` (robot poses
  // relative to now) is not scored.
  std::vector<Candidate> coarseSearch(const std::vector<RayPoint>& axis,
                                      const geometry::Pose2& center, double radius, double step,
                                      double heading_tolerance,
                                      const std::vector<geometry::Pose2>& past) const;
  // Refines the candidates on the full model; with `belief` (refined already), sorted, best
  // first.
  std::vector<Candidate> rank(std::vector<Candidate> candidates, const Candidate& belief,
                              const std::vector<RayPoint>& points) const;
  // Re-initialises the belief on the distinct hypotheses of `ranked` (sweep_modes, within
  // sweep_min_weight of the best); returns how far the best is from `from` (m).
  double adoptHypotheses(const std::vector<Candidate>& ranked, const geometry::Pose2& from);
  // Local search of the full model's log-likelihood from `pose` (returns the best).
  double refine(geometry::Pose2& pose, const std::vector<RayPoint>& points) const;
  // The set's bounding box and weighted sums (in the particles' order, as the mean shifts add
  // them), so that a mean shift whose circle holds the whole box need not visit the particles.
  struct SetSums {
    double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
    double sx = 0.0, sy = 0.0, sw = 0.0;
    // Every particle within sqrt(r2) of (cx, cy): the box's farthest corner is, and no
    // particle's dx * dx + dy * dy (rounded as the loops round it) exceeds the corner's.
    bool within(double cx, double cy, double r2) const;
  };
  // Weighted mean (x, y) and weight of the particles within cluster_radius of (cx, cy).
  double clusterAround(double& cx, double& cy, const SetSums& set) const;

  // The path check's thread. First of the members: a copy or move waits here for the source's
  // check, which reads the members after it (and the destructor waits for it before they go).
  BackgroundJob path_job_;
  McLParams params_;
  LikelihoodField field_;
  std::mt19937_64 rng_;
  // The motion model's draws: Boost.Random's normal is a ziggurat (Marsaglia and Tsang 2000),
  // one 64-bit output and a comparison for most draws, where std::normal_distribution's polar
  // method costs a logarithm and a square root.
  boost::random::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<Particle> particles_;
  std::vector<Particle> scratch_;
  std::vector<double> weights_scratch_;
  std::vector<double> log_w_;
  std::vector<std::size_t> indices_;
  std::vector<RayPoint> ray_points_;                     // cone_rays consecutive points per beam
  std::vector<double> ray_x_, ray_y_, ray_ux_, ray_uy_;  // their endPointColumns, for weigh()
  std::vector<double> heading_cos_, heading_sin_;        // the particles', weigh() to the estimate
  bool avx2_ = false;    // endPointCells four a vector (the CPU has AVX2)
  bool avx512_ = false;  // and eight (AVX-512F and DQ)
  std::vector<std::uint64_t> kld_bins_;
  std::vector<double> cone_cos_;
  std::vector<double> cone_sin_;
  double cos_max_incidence_ = 0.5;
  double explained_hit_ = 0.0;         // hit likelihood at beam_skip_distance
  std::vector<double> beam_p_;         // particles x beams, row-major
  std::vector<std::uint8_t> beam_ok_;  // particles x beams: explained
  std::array<std::uint8_t, robot::kNumFrontSonars> skip_{};
  std::uint64_t beams_used_ = 0;
  std::uint64_t beams_skipped_ = 0;

  // Odometry history (ring) for the sonar time compensation.
  static constexpr std::size_t kHistory = 64;
  std::array<double, kHistory> hist_t_{};
  std::array<geometry::Pose2, kHistory> hist_pose_{};
  std::size_t hist_count_ = 0;
  std::size_t hist_head_ = 0;  // next write position

  std::array<double, robot::kNumFrontSonars> last_used_stamp_{};
  geometry::Pose2 odom_;            // latest odometry pose
  geometry::Pose2 odom_at_update_;  // odometry pose at the last filter update
  geometry::Pose2 correction_;
  geometry::Pose2 estimate_at_update_;
  Spread spread_;
  Health health_;
  std::vector<std::int32_t> free_cells_;  // candidate cells of recovery and global particles
  // The coarse search's view of the field, one byte per cell: the distance to the nearest
  // reflector in kCodeFar steps up to max_dist (kCodeFar: beyond), kCodeUnknown set when that
  // reflector is unknown space, kCodeInside deep inside an obstacle; and whether the robot's
  // centre may stand there (free, path_clearance from a reflector).
  static constexpr int kCodeFar = 126;
  static constexpr int kCodeUnknown = 0x80;
  static constexpr std::size_t kCodeInside = 0xFF;
  std::vector<std::uint8_t> coarse_code_;
  std::vector<std::uint8_t> coarse_drivable_;
  // The same two, with a border of coarse_pad_ cells on every side (codes kCodeInside: an end
  // point beyond the map scores as one deep inside; not drivable), so that the coarse search's
  // look-up of a reading is one addition to the position's index, with no bounds check.
  std::vector<std::uint8_t> padded_code_;
  std::vector<std::uint8_t> padded_drivable_;
  int coarse_pad_ = 0;
  int padded_width_ = 0;
  std::size_t capacity_ = 0;  // the most particles the set can hold
  std::uint64_t filter_updates_ = 0;
  std::uint64_t resamplings_ = 0;
  std::size_t beam_cursor_ = 0;  // rotates the subsampled beams

  // Relocalization sweep.
  static constexpr std::size_t kSweepCapacity = 1024;
  bool sweep_active_ = false;
  double sweep_turned_ = 0.0;      // rad of odometry rotation since the start
  double sweep_last_theta_ = 0.0;  // odometry heading at the last update()
  geometry::Pose2 sweep_center_;   // estimate when it started
  std::vector<KeptReading> sweep_;
  std::vector<RayPoint> sweep_points_;  // scratch of finishSweep()

  // Path check: the window's readings from path_begin_ on (older ones are dropped in blocks,
  // so that update() does not allocate), and the robot's odometry pose every metre.
  static constexpr std::size_t kPathCapacity = 2048;
  std::vector<KeptReading> path_;
  std::size_t path_begin_ = 0;
  std::vector<std::pair<geometry::Pose2, double>> path_poses_;  // (odometry pose, travel)
  std::size_t path_poses_max_ = 0;                              // the most it keeps
  double travel_ = 0.0;  // m of odometry translation since the start
  PathState path_state_;
  double last_check_travel_ = 0.0;  // travel_ at the last check
  double window_start_ = 0.0;       // travel_ where the window's readings begin
  // The check launched last: its inputs, its working memory and what it found (the job's while
  // it runs), whether it is yet to be applied, at the first update() from when (now_s), and the
  // belief it was launched on (belief_epoch_ counts the beliefs: resets, relocalizations).
  PathCheckInput path_in_;
  PathScratch path_scratch_;
  PathCheckOutcome path_out_;
  bool path_in_flight_ = false;
  double path_apply_s_ = 0.0;
  std::uint64_t path_launch_epoch_ = 0;
  std::uint64_t belief_epoch_ = 0;
};

}  // namespace p3dx::localization
