//! Safe Rust over topomatch's C ABI (`include/topomatch.h`): retrieval of deformable 3D models by
//! their topology.
//!
//! ```no_run
//! let ctx = topomatch::Context::new()?;
//! let a = ctx.load_mesh("cat0.off", &Default::default())?.describe(&Default::default())?;
//! let b = ctx.load_mesh("cat1.off", &Default::default())?.describe(&Default::default())?;
//! println!("{}", a.distance(&b, None)?);
//! # Ok::<(), topomatch::Error>(())
//! ```
//!
//! Every non-OK status is an [`Error`] carrying the status and the calling thread's message from
//! the context. Objects free their handles on `Drop`; each keeps its [`Context`] alive, so they
//! may be dropped in any order. Thread contract (from the header): a context may be shared by
//! threads, meshes and signatures are immutable and may be read by many threads at once, so all
//! three are `Send + Sync`; so is an [`Index`], which takes its own writer lock.

pub mod sys;

use std::ffi::{CStr, CString};
use std::fmt;
use std::mem::MaybeUninit;
use std::os::raw::{c_char, c_void};
use std::os::unix::ffi::OsStrExt;
use std::path::Path;
use std::ptr;
use std::sync::Arc;

pub use sys::tm_batch_options as BatchOptions;
pub use sys::tm_bdla_describe_options as BdlaDescribeOptions;
pub use sys::tm_centre_result as CentreResult;
pub use sys::tm_creature_options as CreatureOptions;
pub use sys::tm_d2_describe_options as D2DescribeOptions;
pub use sys::tm_describe_options as DescribeOptions;
pub use sys::tm_distance_options as DistanceOptions;
pub use sys::tm_feature as Feature;
pub use sys::tm_flow as Flow;
pub use sys::tm_fused_distance_options as FusedDistanceOptions;
pub use sys::tm_heat_describe_options as HeatDescribeOptions;
pub use sys::tm_heat_distance_options as HeatDistanceOptions;
pub use sys::tm_index_hit as Hit;
pub use sys::tm_index_options as IndexOptions;
pub use sys::tm_index_query_stats as QueryStats;
pub use sys::tm_mesh_info as MeshInfo;
pub use sys::tm_mesh_options as MeshOptions;
pub use sys::tm_mlsd_describe_options as MlsdDescribeOptions;
pub use sys::tm_mlsd_distance_options as MlsdDistanceOptions;
pub use sys::tm_mrg_describe_options as MrgDescribeOptions;
pub use sys::tm_mrg_distance_options as MrgDistanceOptions;
pub use sys::tm_treesha_describe_options as TreeShaDescribeOptions;
pub use sys::tm_treesha_distance_options as TreeShaDistanceOptions;
pub use sys::tm_strings_describe_options as StringsDescribeOptions;
pub use sys::tm_strings_distance_options as StringsDistanceOptions;

// ---------------------------------------------------------------------------------------------
// Errors

/// A non-OK `tm_status` and the library's message for it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub status: i32,
    pub message: String,
}

impl Error {
    fn new(status: i32, message: impl Into<String>) -> Error {
        Error {
            status,
            message: message.into(),
        }
    }
    /// The status's name, e.g. "TM_ERROR_TRUNCATED".
    pub fn status_name(&self) -> &'static str {
        status_string(self.status)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.message.is_empty() {
            write!(f, "{}", self.status_name())
        } else {
            write!(f, "{}: {}", self.status_name(), self.message)
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

fn static_str(p: *const c_char) -> &'static str {
    if p.is_null() {
        return "";
    }
    // The library's names and version string are static and ASCII.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap_or("")
}

/// The static name of a status ("TM_UNKNOWN" for values the library does not know).
pub fn status_string(status: i32) -> &'static str {
    static_str(unsafe { sys::tm_status_string(status) })
}

/// (major, minor, patch) of the library actually loaded.
pub fn version() -> (u32, u32, u32) {
    let v = unsafe { sys::tm_version() };
    (v / 10000, v / 100 % 100, v % 100)
}

/// "MAJOR.MINOR.PATCH" of the library actually loaded.
pub fn version_string() -> &'static str {
    static_str(unsafe { sys::tm_version_string() })
}

/// One signature kind as the loaded library has it (`tm_signature_kind_get_info`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureKindInfo {
    pub kind: i32,
    pub name: &'static str,
    pub is_metric: bool,
    pub indexable: bool,
    pub has_features: bool,
    pub has_correspondence: bool,
    /// The saved-form format version written with the default options.
    pub format_version: u32,
    /// The saved-form format versions that load, ascending.
    pub format_versions_read: Vec<u32>,
}

/// What the loaded library has (`tm_capabilities`): its version, every signature kind, the newest
/// saved signature and index format versions it reads, and whether FLANN and Assimp are built in.
#[derive(Clone, Debug)]
pub struct Capabilities {
    pub version: (u32, u32, u32),
    pub kinds: Vec<SignatureKindInfo>,
    pub signature_format_version: u32,
    pub index_format_version: u32,
    pub with_flann: bool,
    pub with_assimp: bool,
}

fn no_context_status(status: sys::tm_status) -> Result<()> {
    if status == sys::TM_OK {
        return Ok(());
    }
    // These calls take no context: their message is the thread's context-less one.
    let message = static_str(unsafe { sys::tm_context_last_error(ptr::null()) }).to_owned();
    Err(Error::new(status, message))
}

/// The loaded library's description of one signature kind; `TM_ERROR_INVALID_ARGUMENT` for a kind
/// it does not have.
pub fn signature_kind_info(kind: i32) -> Result<SignatureKindInfo> {
    let mut i: sys::tm_signature_kind_info = unsafe { std::mem::zeroed() };
    i.struct_size = std::mem::size_of::<sys::tm_signature_kind_info>() as u32;
    no_context_status(unsafe { sys::tm_signature_kind_get_info(kind, &mut i) })?;
    Ok(SignatureKindInfo {
        kind: i.kind,
        name: static_str(i.name),
        is_metric: i.is_metric != 0,
        indexable: i.indexable != 0,
        has_features: i.has_features != 0,
        has_correspondence: i.has_correspondence != 0,
        format_version: i.format_version,
        format_versions_read: (0..32).filter(|v| i.format_versions_read >> v & 1 != 0).collect(),
    })
}

/// What the loaded library has (`tm_capabilities`, then `signature_kind_info` for each kind).
pub fn capabilities() -> Result<Capabilities> {
    let mut c: sys::tm_capabilities_info = unsafe { std::mem::zeroed() };
    c.struct_size = std::mem::size_of::<sys::tm_capabilities_info>() as u32;
    no_context_status(unsafe { sys::tm_capabilities(&mut c) })?;
    let kinds = (0..64)
        .filter(|k| c.signature_kinds >> k & 1 != 0)
        .map(signature_kind_info)
        .collect::<Result<Vec<_>>>()?;
    Ok(Capabilities {
        version: (c.version / 10000, c.version / 100 % 100, c.version % 100),
        kinds,
        signature_format_version: c.signature_format_version,
        index_format_version: c.index_format_version,
        with_flann: c.with_flann != 0,
        with_assimp: c.with_assimp != 0,
    })
}

fn c_path(path: &Path) -> Result<CString> {
    CString::new(path.as_os_str().as_bytes()).map_err(|_| {
        Error::new(
            sys::TM_ERROR_INVALID_ARGUMENT,
            format!("path {:?} contains a NUL byte", path),
        )
    })
}

// ---------------------------------------------------------------------------------------------
// Options: Default is the library's own *_options_init.

/// Runs a library's sized `*_init` on a `T`, told this crate's `size_of::<T>()`: the library writes
/// the defaults of the fields that fit and never past them, whether it is older or newer than this
/// crate (`struct_size` says how many bytes it filled).
///
/// Safety: `init` must be one of the header's sized init functions for `T`.
unsafe fn initialised<T: Copy>(init: unsafe extern "C" fn(*mut T, usize) -> sys::tm_status) -> T {
    let mut value = MaybeUninit::<T>::zeroed();
    let status = init(value.as_mut_ptr(), std::mem::size_of::<T>());
    // Fails only for a size below the library's first release, which this crate's structs are not.
    assert!(
        status == sys::TM_OK,
        "{}: {}",
        status_string(status),
        static_str(sys::tm_context_last_error(ptr::null()))
    );
    value.assume_init()
}

macro_rules! default_from_init {
    ($t:ty, $init:path) => {
        impl Default for $t {
            fn default() -> Self {
                unsafe { initialised::<$t>($init) }
            }
        }
    };
}

default_from_init!(sys::tm_mesh_options, sys::tm_mesh_options_init);
default_from_init!(sys::tm_creature_options, sys::tm_creature_options_init);
default_from_init!(sys::tm_describe_options, sys::tm_describe_options_init);
default_from_init!(sys::tm_heat_describe_options, sys::tm_heat_describe_options_init);
default_from_init!(sys::tm_bdla_describe_options, sys::tm_bdla_describe_options_init);
default_from_init!(sys::tm_d2_describe_options, sys::tm_d2_describe_options_init);
default_from_init!(sys::tm_mlsd_describe_options, sys::tm_mlsd_describe_options_init);
default_from_init!(sys::tm_strings_describe_options, sys::tm_strings_describe_options_init);
default_from_init!(sys::tm_mrg_describe_options, sys::tm_mrg_describe_options_init);
default_from_init!(sys::tm_heat_distance_options, sys::tm_heat_distance_options_init);
default_from_init!(sys::tm_fused_distance_options, sys::tm_fused_distance_options_init);
default_from_init!(sys::tm_mlsd_distance_options, sys::tm_mlsd_distance_options_init);
default_from_init!(sys::tm_strings_distance_options, sys::tm_strings_distance_options_init);
default_from_init!(sys::tm_mrg_distance_options, sys::tm_mrg_distance_options_init);
default_from_init!(sys::tm_treesha_describe_options, sys::tm_treesha_describe_options_init);
default_from_init!(sys::tm_treesha_distance_options, sys::tm_treesha_distance_options_init);
default_from_init!(sys::tm_distance_options, sys::tm_distance_options_init);
default_from_init!(sys::tm_index_options, sys::tm_index_options_init);
default_from_init!(sys::tm_batch_options, sys::tm_batch_options_init);

// ---------------------------------------------------------------------------------------------
// Per-kind options, chained from DescribeOptions::next and DistanceOptions::next for one call

/// A link of the C ABI's chains: the wrapper sets its `struct_size` (never above the copy's),
/// `type` and `next`, whatever safe code left in them.
trait Link: Copy {
    const TYPE: sys::tm_options_type;
    fn header(&mut self) -> (&mut u32, &mut u32, &mut *const c_void);
}

macro_rules! link {
    ($t:ty, $type:expr) => {
        impl Link for $t {
            const TYPE: sys::tm_options_type = $type;
            fn header(&mut self) -> (&mut u32, &mut u32, &mut *const c_void) {
                (&mut self.struct_size, &mut self.r#type, &mut self.next)
            }
        }
    };
}

link!(sys::tm_heat_describe_options, sys::TM_OPTIONS_HEAT_DESCRIBE);
link!(sys::tm_bdla_describe_options, sys::TM_OPTIONS_BDLA_DESCRIBE);
link!(sys::tm_d2_describe_options, sys::TM_OPTIONS_D2_DESCRIBE);
link!(sys::tm_mlsd_describe_options, sys::TM_OPTIONS_MLSD_DESCRIBE);
link!(sys::tm_strings_describe_options, sys::TM_OPTIONS_STRINGS_DESCRIBE);
link!(sys::tm_mrg_describe_options, sys::TM_OPTIONS_MRG_DESCRIBE);
link!(sys::tm_heat_distance_options, sys::TM_OPTIONS_HEAT_DISTANCE);
link!(sys::tm_fused_distance_options, sys::TM_OPTIONS_FUSED_DISTANCE);
link!(sys::tm_mlsd_distance_options, sys::TM_OPTIONS_MLSD_DISTANCE);
link!(sys::tm_strings_distance_options, sys::TM_OPTIONS_STRINGS_DISTANCE);
link!(sys::tm_mrg_distance_options, sys::TM_OPTIONS_MRG_DISTANCE);
link!(sys::tm_treesha_describe_options, sys::TM_OPTIONS_TREESHA_DESCRIBE);
link!(sys::tm_treesha_distance_options, sys::TM_OPTIONS_TREESHA_DISTANCE);

/// Puts the copy in `slot` (if any) in front of the chain at `head`.
fn push_link<T: Link>(slot: &mut Option<T>, head: &mut *const c_void) {
    if let Some(link) = slot.as_mut() {
        let (size, ty, next) = link.header();
        *size = (*size).min(std::mem::size_of::<T>() as u32);
        *ty = T::TYPE;
        *next = *head;
        *head = link as *const T as *const c_void;
    }
}

/// The per-kind describe options of one call, each chained from `DescribeOptions::next` (the C
/// ABI's chain) by the `*_with` methods ([`Mesh::describe_with`],
/// [`Context::describe_batch_with`], [`Index::query_mesh_with`]). The default chains nothing. A
/// link's fields replace the `DescribeOptions` fields of the same meaning; start each from its
/// `Default` (the library's values). Its `type` and `next` are the wrapper's to set. A link is
/// checked whatever the kind described; the kinds it is not for ignore it.
///
/// ```no_run
/// # let ctx = topomatch::Context::new()?;
/// # let mesh = ctx.load_mesh("cat0.off", &Default::default())?;
/// let heat = topomatch::HeatDescribeOptions { times: 4, quantiles: 5, ..Default::default() };
/// let kinds = topomatch::KindOptions::default().with_heat(heat);
/// let signature = mesh.describe_with(&Default::default(), &kinds, None)?;
/// # Ok::<(), topomatch::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default)]
#[non_exhaustive] // a kind's new options arrive as a new field here
pub struct KindOptions {
    /// The heat kind's describe parameters (`TM_SIGNATURE_HEAT` and the heat part of
    /// `TM_SIGNATURE_FUSED`): eigenpairs, times, min_time, max_time, quantiles and spectrum, in
    /// place of `DescribeOptions::heat_eigenpairs` and `heat_spectrum`.
    pub heat: Option<HeatDescribeOptions>,
    /// BDLA's (and the fused kind's BDLA part): seed_count and normal_angle_threshold_deg in place
    /// of the shared ones, and min_final_fraction and distances (0.5.0).
    pub bdla: Option<BdlaDescribeOptions>,
    /// D2's sample_pairs, bins and seed, in place of `DescribeOptions::d2_*`.
    pub d2: Option<D2DescribeOptions>,
    /// MLSD's min_branch_fraction, centre_samples and noise_filter (0.5.0).
    pub mlsd: Option<MlsdDescribeOptions>,
    /// The strings kind's (and the fused kind's strings part): `DescribeOptions::strings_*`, and
    /// tip_radius_factor and node_spacing_factor (0.5.0).
    pub strings: Option<StringsDescribeOptions>,
    /// MRG's resolution and base_vertices, in place of `DescribeOptions::mrg_*`.
    pub mrg: Option<MrgDescribeOptions>,
    /// TreeSha's eigenpairs, times, time factors and persistence threshold (0.6.0).
    pub treesha: Option<TreeShaDescribeOptions>,
}

impl KindOptions {
    /// These options with the heat link `heat`.
    pub fn with_heat(mut self, heat: HeatDescribeOptions) -> KindOptions {
        self.heat = Some(heat);
        self
    }
    /// These options with the BDLA link `bdla`.
    pub fn with_bdla(mut self, bdla: BdlaDescribeOptions) -> KindOptions {
        self.bdla = Some(bdla);
        self
    }
    /// These options with the D2 link `d2`.
    pub fn with_d2(mut self, d2: D2DescribeOptions) -> KindOptions {
        self.d2 = Some(d2);
        self
    }
    /// These options with the MLSD link `mlsd`.
    pub fn with_mlsd(mut self, mlsd: MlsdDescribeOptions) -> KindOptions {
        self.mlsd = Some(mlsd);
        self
    }
    /// These options with the strings link `strings`.
    pub fn with_strings(mut self, strings: StringsDescribeOptions) -> KindOptions {
        self.strings = Some(strings);
        self
    }
    /// These options with the MRG link `mrg`.
    pub fn with_mrg(mut self, mrg: MrgDescribeOptions) -> KindOptions {
        self.mrg = Some(mrg);
        self
    }
    /// These options with the TreeSha link `treesha`.
    pub fn with_treesha(mut self, treesha: TreeShaDescribeOptions) -> KindOptions {
        self.treesha = Some(treesha);
        self
    }
}

/// The per-kind distance options of one call, each chained from `DistanceOptions::next` by
/// [`Signature::distance_with`], [`Signature::match_with_kinds`] and [`Context::index_with`]. The
/// default chains nothing. A link's fields replace the `DistanceOptions` fields of the same
/// meaning (which the library still checks); start each from its `Default`.
///
/// ```no_run
/// # let ctx = topomatch::Context::new()?;
/// # let a = ctx.load_mesh("cat0.off", &Default::default())?.describe(&Default::default())?;
/// # let b = ctx.load_mesh("cat1.off", &Default::default())?.describe(&Default::default())?;
/// let heat = topomatch::HeatDistanceOptions { spectrum_weight: 0.02, ..Default::default() };
/// let kinds = topomatch::KindDistanceOptions::default().with_heat(heat);
/// let d = a.distance_with(&b, None, &kinds)?;
/// # Ok::<(), topomatch::Error>(())
/// ```
#[derive(Clone, Copy, Debug, Default)]
#[non_exhaustive] // a kind's new options arrive as a new field here
pub struct KindDistanceOptions {
    /// The heat kind's (and the fused kind's heat part): spectrum_weight, in place of
    /// `DistanceOptions::heat_spectrum_weight`.
    pub heat: Option<HeatDistanceOptions>,
    /// The fused kind's strings_weight and heat_exponent, in place of `fused_*`.
    pub fused: Option<FusedDistanceOptions>,
    /// MLSD's w_t and w_s, in place of `mlsd_w_t` and `mlsd_w_s`.
    pub mlsd: Option<MlsdDistanceOptions>,
    /// The strings kind's (and the fused kind's strings part) alpha, in place of `strings_alpha`.
    pub strings: Option<StringsDistanceOptions>,
    /// MRG's weight, in place of `mrg_weight`.
    pub mrg: Option<MrgDistanceOptions>,
    /// TreeSha's graph kernel widths (0.6.0).
    pub treesha: Option<TreeShaDistanceOptions>,
}

impl KindDistanceOptions {
    /// These options with the heat link `heat`.
    pub fn with_heat(mut self, heat: HeatDistanceOptions) -> KindDistanceOptions {
        self.heat = Some(heat);
        self
    }
    /// These options with the fused link `fused`.
    pub fn with_fused(mut self, fused: FusedDistanceOptions) -> KindDistanceOptions {
        self.fused = Some(fused);
        self
    }
    /// These options with the MLSD link `mlsd`.
    pub fn with_mlsd(mut self, mlsd: MlsdDistanceOptions) -> KindDistanceOptions {
        self.mlsd = Some(mlsd);
        self
    }
    /// These options with the strings link `strings`.
    pub fn with_strings(mut self, strings: StringsDistanceOptions) -> KindDistanceOptions {
        self.strings = Some(strings);
        self
    }
    /// These options with the MRG link `mrg`.
    pub fn with_mrg(mut self, mrg: MrgDistanceOptions) -> KindDistanceOptions {
        self.mrg = Some(mrg);
        self
    }
    /// These options with the TreeSha link `treesha`.
    pub fn with_treesha(mut self, treesha: TreeShaDistanceOptions) -> KindDistanceOptions {
        self.treesha = Some(treesha);
        self
    }
}

/// Runs `call` with a copy of `options` whose `next` chains copies of the links of `kinds`, alive
/// for the call. The caller's own raw `next` pointers are never passed on (safe code could leave
/// them dangling), and a link's `struct_size` never claims more than the copy holds.
fn with_chain<R>(
    options: &DescribeOptions,
    kinds: &KindOptions,
    call: impl FnOnce(&mut sys::tm_describe_options) -> R,
) -> R {
    let mut o = *options;
    let (mut heat, mut bdla, mut d2, mut mlsd, mut strings, mut mrg, mut treesha) =
        (kinds.heat, kinds.bdla, kinds.d2, kinds.mlsd, kinds.strings, kinds.mrg, kinds.treesha);
    let mut head = ptr::null();
    push_link(&mut treesha, &mut head);
    push_link(&mut mrg, &mut head);
    push_link(&mut strings, &mut head);
    push_link(&mut mlsd, &mut head);
    push_link(&mut d2, &mut head);
    push_link(&mut bdla, &mut head);
    push_link(&mut heat, &mut head);
    o.next = head;
    call(&mut o)
}

/// As [`with_chain`] for the distance options (`None`: the library's defaults).
fn with_distance_chain<R>(
    options: Option<&DistanceOptions>,
    kinds: &KindDistanceOptions,
    call: impl FnOnce(&sys::tm_distance_options) -> R,
) -> R {
    let mut o = options.copied().unwrap_or_default();
    let (mut heat, mut fused, mut mlsd, mut strings, mut mrg, mut treesha) =
        (kinds.heat, kinds.fused, kinds.mlsd, kinds.strings, kinds.mrg, kinds.treesha);
    let mut head = ptr::null();
    push_link(&mut treesha, &mut head);
    push_link(&mut mrg, &mut head);
    push_link(&mut strings, &mut head);
    push_link(&mut mlsd, &mut head);
    push_link(&mut fused, &mut head);
    push_link(&mut heat, &mut head);
    o.next = head;
    call(&o)
}

// ---------------------------------------------------------------------------------------------
// Progress callbacks

/// A progress callback: called on the calling thread with the fraction done (0 to 1) and the stage
/// about to run; return `false` to cancel, and the call fails with `TM_ERROR_CANCELLED`. A panic in
/// it never unwinds into the library: the call is cancelled, the library cleans up, and the panic
/// resumes when the call has returned.
pub type ProgressFn<'a> = &'a mut dyn FnMut(f64, &str) -> bool;

struct ProgressState<'a, 'b> {
    f: &'a mut (dyn FnMut(f64, &str) -> bool + 'b),
    panic: Option<Box<dyn std::any::Any + Send + 'static>>,
}

unsafe extern "C" fn progress_trampoline(user: *mut c_void, fraction: f64, stage: *const c_char) -> i32 {
    if user.is_null() {
        return 1;
    }
    let state = &mut *(user as *mut ProgressState);
    if state.panic.is_some() {
        return 1; // already panicked: keep cancelling
    }
    let stage = if stage.is_null() {
        std::borrow::Cow::Borrowed("")
    } else {
        CStr::from_ptr(stage).to_string_lossy()
    };
    let f = &mut state.f;
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(fraction, &stage))) {
        Ok(true) => 0,
        Ok(false) => 1,
        Err(payload) => {
            state.panic = Some(payload);
            1
        }
    }
}

/// Runs `call` with the C callback and user data for `progress` (None: no callback), then re-raises
/// a panic the closure raised, now that no C frame is below it.
fn with_progress<R>(progress: Option<ProgressFn<'_>>, call: impl FnOnce(sys::tm_progress_fn, *mut c_void) -> R) -> R {
    match progress {
        None => call(None, ptr::null_mut()),
        Some(f) => {
            let mut state = ProgressState { f, panic: None };
            let result = call(
                Some(progress_trampoline),
                &mut state as *mut ProgressState as *mut c_void,
            );
            if let Some(payload) = state.panic.take() {
                std::panic::resume_unwind(payload);
            }
            result
        }
    }
}

/// Mesh file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Auto = sys::TM_FORMAT_AUTO as isize,
    Obj = sys::TM_FORMAT_OBJ as isize,
    Off = sys::TM_FORMAT_OFF as isize,
    Ply = sys::TM_FORMAT_PLY as isize,
    Stl = sys::TM_FORMAT_STL as isize,
    /// glTF, FBX, COLLADA, ... through Assimp, when the library is built with it (load only).
    Assimp = sys::TM_FORMAT_ASSIMP as isize,
}

/// Geodesic solvers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geodesic {
    Dijkstra = sys::TM_GEODESIC_DIJKSTRA as isize,
    Heat = sys::TM_GEODESIC_HEAT as isize,
    FastMarching = sys::TM_GEODESIC_FAST_MARCHING as isize,
}

/// Signature kinds (`DescribeOptions::kind`).
pub const KIND_BDLA: i32 = sys::TM_SIGNATURE_BDLA;
pub const KIND_D2: i32 = sys::TM_SIGNATURE_D2;
pub const KIND_MLSD: i32 = sys::TM_SIGNATURE_MLSD;
pub const KIND_STRINGS: i32 = sys::TM_SIGNATURE_STRINGS;
pub const KIND_MRG: i32 = sys::TM_SIGNATURE_MRG;
pub const KIND_FUSED: i32 = sys::TM_SIGNATURE_FUSED;
pub const KIND_HEAT: i32 = sys::TM_SIGNATURE_HEAT;
pub const KIND_TREESHA: i32 = sys::TM_SIGNATURE_TREESHA;

// ---------------------------------------------------------------------------------------------
// Context

type LogFn = Box<dyn Fn(i32, &str) + Send + Sync>;

struct ContextInner {
    ptr: *mut sys::tm_context,
    // Boxed twice so the C side holds a thin pointer; lives until tm_context_destroy.
    _log: Option<Box<LogFn>>,
}

// The header: "A tm_context may be shared by threads: its last-error message is kept per thread and
// its log callback may be called from any thread that uses it" (hence LogFn: Send + Sync).
unsafe impl Send for ContextInner {}
unsafe impl Sync for ContextInner {}

impl Drop for ContextInner {
    fn drop(&mut self) {
        // Runs only when the last Mesh / Signature holding this Arc is gone, as the header requires.
        unsafe { sys::tm_context_destroy(self.ptr) }
    }
}

unsafe extern "C" fn log_trampoline(user: *mut c_void, level: i32, message: *const c_char) {
    if user.is_null() || message.is_null() {
        return;
    }
    let f = &*(user as *const LogFn);
    let text = CStr::from_ptr(message).to_string_lossy();
    // A panic must not unwind into C.
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(level, &text)));
}

/// The per-thread last error and the log callback. Cloning shares the same C context.
#[derive(Clone)]
pub struct Context {
    inner: Arc<ContextInner>,
}

impl Context {
    pub fn new() -> Result<Context> {
        Self::create(None, sys::TM_LOG_WARNING)
    }

    /// A context whose messages of level <= `level` (sys::TM_LOG_*) go to `log`.
    pub fn with_log<F: Fn(i32, &str) + Send + Sync + 'static>(level: i32, log: F) -> Result<Context> {
        Self::create(Some(Box::new(Box::new(log))), level)
    }

    fn create(log: Option<Box<LogFn>>, level: i32) -> Result<Context> {
        let mut o = unsafe { initialised(sys::tm_context_options_init) };
        o.log_level = level;
        if let Some(f) = &log {
            o.log_callback = Some(log_trampoline);
            o.log_user_data = &**f as *const LogFn as *mut c_void;
        }
        let mut ptr = ptr::null_mut();
        let status = unsafe { sys::tm_context_create(&o, &mut ptr) };
        if status != sys::TM_OK {
            return Err(Error::new(status, "tm_context_create failed"));
        }
        Ok(Context {
            inner: Arc::new(ContextInner { ptr, _log: log }),
        })
    }

    fn raw(&self) -> *mut sys::tm_context {
        self.inner.ptr
    }

    fn check(&self, status: i32) -> Result<()> {
        if status == sys::TM_OK {
            return Ok(());
        }
        // Per-thread: read on the thread that made the call, before its next call.
        let message = unsafe { sys::tm_context_last_error(self.raw()) };
        let message = if message.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned()
        };
        Err(Error::new(status, message))
    }

    fn mesh(&self, ptr: *mut sys::tm_mesh) -> Mesh {
        Mesh { ctx: self.clone(), ptr }
    }

    /// Load and repair a mesh file (.obj .off .ply .stl, else sniffed from the content).
    pub fn load_mesh(&self, path: impl AsRef<Path>, options: &MeshOptions) -> Result<Mesh> {
        let path = c_path(path.as_ref())?;
        let mut out = ptr::null_mut();
        self.check(unsafe { sys::tm_mesh_load(self.raw(), path.as_ptr(), options, &mut out) })?;
        Ok(self.mesh(out))
    }

    /// Load a mesh from bytes in memory.
    pub fn mesh_from_bytes(&self, data: &[u8], format: Format, options: &MeshOptions) -> Result<Mesh> {
        let mut out = ptr::null_mut();
        self.check(unsafe {
            sys::tm_mesh_load_memory(
                self.raw(),
                data.as_ptr() as *const c_void,
                data.len(),
                format as i32,
                options,
                &mut out,
            )
        })?;
        Ok(self.mesh(out))
    }

    /// A mesh from an engine's vertex buffer: vertex i's position is
    /// `positions[i * stride .. i * stride + 3]` (stride in floats, >= 3; 3 for packed xyz), and
    /// triangles from `indices` (3 per triangle). Nothing is read outside the slices.
    pub fn create_mesh(
        &self,
        positions: &[f32],
        stride: usize,
        indices: &[u32],
        options: &MeshOptions,
    ) -> Result<Mesh> {
        let (count, stride_bytes) = vertex_layout(positions.len(), stride, std::mem::size_of::<f32>())?;
        let mut view = self.view(count, stride_bytes, indices);
        view.positions = positions.as_ptr();
        self.create_from_view(&view, options)
    }

    /// As [`Context::create_mesh`], with double-precision positions.
    pub fn create_mesh_f64(
        &self,
        positions: &[f64],
        stride: usize,
        indices: &[u32],
        options: &MeshOptions,
    ) -> Result<Mesh> {
        let (count, stride_bytes) = vertex_layout(positions.len(), stride, std::mem::size_of::<f64>())?;
        let mut view = self.view(count, stride_bytes, indices);
        view.positions_f64 = positions.as_ptr();
        self.create_from_view(&view, options)
    }

    fn view(&self, count: usize, stride_bytes: usize, indices: &[u32]) -> sys::tm_mesh_view {
        let mut v = unsafe { initialised(sys::tm_mesh_view_init) };
        v.vertex_count = count;
        v.vertex_stride = stride_bytes;
        v.indices = indices.as_ptr();
        v.index_count = indices.len();
        v
    }

    fn create_from_view(&self, view: &sys::tm_mesh_view, options: &MeshOptions) -> Result<Mesh> {
        let mut out = ptr::null_mut();
        self.check(unsafe { sys::tm_mesh_create(self.raw(), view, options, &mut out) })?;
        Ok(self.mesh(out))
    }

    /// A synthetic articulated creature (`tm_mesh_create_creature`).
    pub fn creature(&self, creature: &CreatureOptions, options: &MeshOptions) -> Result<Mesh> {
        let mut out = ptr::null_mut();
        self.check(unsafe { sys::tm_mesh_create_creature(self.raw(), creature, options, &mut out) })?;
        Ok(self.mesh(out))
    }

    /// A signature from its serialised bytes.
    pub fn signature_from_bytes(&self, data: &[u8]) -> Result<Signature> {
        let mut out = ptr::null_mut();
        self.check(unsafe {
            sys::tm_signature_deserialize(self.raw(), data.as_ptr() as *const c_void, data.len(), &mut out)
        })?;
        Ok(Signature {
            ctx: self.clone(),
            ptr: out,
        })
    }

    /// Describes every mesh (each as [`Mesh::describe`] would) on `threads` threads (0 or 1: the
    /// calling thread only), all or nothing. `progress` (see [`ProgressFn`]) is called on the
    /// calling thread after each mesh; returning false cancels with `TM_ERROR_CANCELLED`.
    pub fn describe_batch(
        &self,
        meshes: &[&Mesh],
        options: &DescribeOptions,
        threads: u32,
        progress: Option<ProgressFn<'_>>,
    ) -> Result<Vec<Signature>> {
        self.describe_batch_with(meshes, options, &KindOptions::default(), threads, progress)
    }

    /// As [`Context::describe_batch`], with the per-kind options `kinds` (see [`KindOptions`]).
    pub fn describe_batch_with(
        &self,
        meshes: &[&Mesh],
        options: &DescribeOptions,
        kinds: &KindOptions,
        threads: u32,
        progress: Option<ProgressFn<'_>>,
    ) -> Result<Vec<Signature>> {
        let raw: Vec<*const sys::tm_mesh> = meshes.iter().map(|m| m.ptr as *const sys::tm_mesh).collect();
        let mut out: Vec<*mut sys::tm_signature> = vec![ptr::null_mut(); meshes.len()];
        let status = with_progress(progress, |callback, user| {
            with_chain(options, kinds, |describe| {
                describe.progress = None; // the library does not call it in a batch
                describe.progress_user_data = ptr::null_mut();
                let mut b: sys::tm_batch_options = Default::default();
                b.num_threads = threads;
                b.progress = callback;
                b.progress_user_data = user;
                unsafe {
                    sys::tm_signature_compute_batch(self.raw(), raw.as_ptr(), raw.len(), describe, &b, out.as_mut_ptr())
                }
            })
        });
        // All or nothing: on failure every entry is NULL and nothing is owned.
        self.check(status)?;
        Ok(out
            .into_iter()
            .map(|ptr| Signature { ctx: self.clone(), ptr })
            .collect())
    }

    /// An empty metric index of BDLA signatures; the distance options are fixed for its life.
    pub fn index(&self, options: &IndexOptions) -> Result<Index> {
        let mut o = *options;
        o.progress = None; // not offered by this wrapper: the pointer would outlive `options`
        o.progress_user_data = ptr::null_mut();
        let mut out = ptr::null_mut();
        self.check(unsafe { sys::tm_index_create(self.raw(), &o, &mut out) })?;
        Ok(Index {
            ctx: self.clone(),
            ptr: out,
        })
    }

    /// As [`Context::index`], with the distance options `distance` (`None`: the library's) and
    /// the per-kind distance options `kinds` chained from them (see [`KindDistanceOptions`]), in
    /// place of `options.distance`.
    pub fn index_with(
        &self,
        options: &IndexOptions,
        distance: Option<&DistanceOptions>,
        kinds: &KindDistanceOptions,
    ) -> Result<Index> {
        with_distance_chain(distance, kinds, |d| {
            let o = IndexOptions {
                distance: d,
                ..*options
            };
            self.index(&o)
        })
    }

    pub fn load_index(&self, path: impl AsRef<Path>) -> Result<Index> {
        let path = c_path(path.as_ref())?;
        let mut out = ptr::null_mut();
        self.check(unsafe { sys::tm_index_load(self.raw(), path.as_ptr(), &mut out) })?;
        Ok(Index {
            ctx: self.clone(),
            ptr: out,
        })
    }

    pub fn index_from_bytes(&self, data: &[u8]) -> Result<Index> {
        let mut out = ptr::null_mut();
        self.check(unsafe {
            sys::tm_index_deserialize(self.raw(), data.as_ptr() as *const c_void, data.len(), &mut out)
        })?;
        Ok(Index {
            ctx: self.clone(),
            ptr: out,
        })
    }

    pub fn load_signature(&self, path: impl AsRef<Path>) -> Result<Signature> {
        let path = c_path(path.as_ref())?;
        let mut out = ptr::null_mut();
        self.check(unsafe { sys::tm_signature_load(self.raw(), path.as_ptr(), &mut out) })?;
        Ok(Signature {
            ctx: self.clone(),
            ptr: out,
        })
    }
}

/// (vertex count, stride in bytes) of a buffer of `len` scalars with `stride` scalars per vertex.
fn vertex_layout(len: usize, stride: usize, scalar: usize) -> Result<(usize, usize)> {
    if stride < 3 {
        return Err(Error::new(
            sys::TM_ERROR_INVALID_ARGUMENT,
            format!("stride {} is below 3", stride),
        ));
    }
    let count = if len < 3 { 0 } else { (len - 3) / stride + 1 };
    Ok((count, stride * scalar))
}

// ---------------------------------------------------------------------------------------------
// Mesh

/// A repaired, immutable triangle mesh.
pub struct Mesh {
    ctx: Context,
    ptr: *mut sys::tm_mesh,
}

// The header: "A tm_mesh is immutable after creation and may be read by many threads at once."
unsafe impl Send for Mesh {}
unsafe impl Sync for Mesh {}

impl Drop for Mesh {
    fn drop(&mut self) {
        unsafe { sys::tm_mesh_destroy(self.ptr) }
    }
}

impl Mesh {
    pub fn info(&self) -> Result<MeshInfo> {
        let mut info: MeshInfo = unsafe { MaybeUninit::zeroed().assume_init() };
        info.struct_size = std::mem::size_of::<MeshInfo>() as u32;
        self.ctx
            .check(unsafe { sys::tm_mesh_get_info(self.ctx.raw(), self.ptr, &mut info) })?;
        Ok(info)
    }

    pub fn vertex_count(&self) -> Result<usize> {
        Ok(self.info()?.vertex_count as usize)
    }

    /// The repaired positions.
    pub fn positions(&self) -> Result<Vec<[f64; 3]>> {
        let n = self.vertex_count()?;
        let mut out = vec![[0.0f64; 3]; n];
        self.ctx.check(unsafe {
            sys::tm_mesh_get_positions(self.ctx.raw(), self.ptr, out.as_mut_ptr() as *mut f64, 3 * n)
        })?;
        Ok(out)
    }

    /// The repaired triangles.
    pub fn indices(&self) -> Result<Vec<[u32; 3]>> {
        let n = self.info()?.face_count as usize;
        let mut out = vec![[0u32; 3]; n];
        self.ctx.check(unsafe {
            sys::tm_mesh_get_indices(self.ctx.raw(), self.ptr, out.as_mut_ptr() as *mut u32, 3 * n)
        })?;
        Ok(out)
    }

    /// Write the repaired mesh (atomically: temporary file, then rename).
    pub fn save(&self, path: impl AsRef<Path>, format: Format, binary: bool) -> Result<()> {
        let path = c_path(path.as_ref())?;
        self.ctx
            .check(unsafe { sys::tm_mesh_save(self.ctx.raw(), self.ptr, path.as_ptr(), format as i32, binary as i32) })
    }

    /// Distance of every vertex from the nearest source (infinity on components without one).
    pub fn geodesic_distance(&self, sources: &[u32], method: Geodesic) -> Result<Vec<f64>> {
        let n = self.vertex_count()?;
        let mut out = vec![0.0; n];
        self.ctx.check(unsafe {
            sys::tm_mesh_geodesic_distance(
                self.ctx.raw(),
                self.ptr,
                sources.as_ptr(),
                sources.len(),
                method as i32,
                out.as_mut_ptr(),
                n,
            )
        })?;
        Ok(out)
    }

    /// The two mutually farthest vertices of the largest component and their edge-path distance.
    pub fn farthest_pair(&self) -> Result<([u32; 2], f64)> {
        let mut v = [0u32; 2];
        let mut d = 0.0;
        self.ctx
            .check(unsafe { sys::tm_mesh_farthest_pair(self.ctx.raw(), self.ptr, v.as_mut_ptr(), &mut d) })?;
        Ok((v, d))
    }

    /// Integral geodesic G(v) (thesis Eq. 4.1) at each vertex.
    pub fn integral_geodesic(&self, vertices: &[u32], method: Geodesic) -> Result<Vec<f64>> {
        let mut out = vec![0.0; vertices.len()];
        self.ctx.check(unsafe {
            sys::tm_mesh_integral_geodesic(
                self.ctx.raw(),
                self.ptr,
                vertices.as_ptr(),
                vertices.len(),
                method as i32,
                out.as_mut_ptr(),
            )
        })?;
        Ok(out)
    }

    pub fn surface_centre(&self, method: Geodesic, exact: bool) -> Result<CentreResult> {
        let mut r: CentreResult = unsafe { MaybeUninit::zeroed().assume_init() };
        r.struct_size = std::mem::size_of::<CentreResult>() as u32;
        self.ctx.check(unsafe {
            sys::tm_mesh_surface_centre(self.ctx.raw(), self.ptr, method as i32, exact as i32, &mut r)
        })?;
        Ok(r)
    }

    /// The mesh's signature (deterministic for the same mesh and options). `options`' raw `next`
    /// pointer is ignored here and in every describing call of this crate: per-kind options go
    /// through [`Mesh::describe_with`].
    pub fn describe(&self, options: &DescribeOptions) -> Result<Signature> {
        self.describe_with(options, &KindOptions::default(), None)
    }

    /// As [`Mesh::describe`], reporting progress to `progress` (see [`ProgressFn`]); `options`'
    /// own raw `progress` pointer is ignored.
    pub fn describe_with_progress(
        &self,
        options: &DescribeOptions,
        progress: Option<ProgressFn<'_>>,
    ) -> Result<Signature> {
        self.describe_with(options, &KindOptions::default(), progress)
    }

    /// As [`Mesh::describe_with_progress`], with the per-kind options `kinds` chained for the call
    /// (see [`KindOptions`]); a value out of range is `TM_ERROR_INVALID_ARGUMENT` with the
    /// library's message.
    pub fn describe_with(
        &self,
        options: &DescribeOptions,
        kinds: &KindOptions,
        progress: Option<ProgressFn<'_>>,
    ) -> Result<Signature> {
        let mut out = ptr::null_mut();
        let status = with_progress(progress, |callback, user| {
            with_chain(options, kinds, |o| {
                o.progress = callback;
                o.progress_user_data = user;
                unsafe { sys::tm_signature_compute(self.ctx.raw(), self.ptr, o, &mut out) }
            })
        });
        self.ctx.check(status)?;
        Ok(Signature {
            ctx: self.ctx.clone(),
            ptr: out,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Signature

/// An immutable signature of one mesh.
pub struct Signature {
    ctx: Context,
    ptr: *mut sys::tm_signature,
}

// The header: "A signature is immutable and may be read by many threads at once."
unsafe impl Send for Signature {}
unsafe impl Sync for Signature {}

impl Drop for Signature {
    fn drop(&mut self) {
        unsafe { sys::tm_signature_destroy(self.ptr) }
    }
}

impl Signature {
    pub fn kind(&self) -> Result<i32> {
        let mut k = 0;
        self.ctx
            .check(unsafe { sys::tm_signature_get_kind(self.ctx.raw(), self.ptr, &mut k) })?;
        Ok(k)
    }

    /// The kind's distance to `other` (BDLA: EMD, a metric). `None`: default weights. `options`'
    /// raw `next` pointer is ignored here and in every distance call of this crate: per-kind
    /// options go through [`Signature::distance_with`].
    pub fn distance(&self, other: &Signature, options: Option<&DistanceOptions>) -> Result<f64> {
        self.distance_with(other, options, &KindDistanceOptions::default())
    }

    /// As [`Signature::distance`], with the per-kind distance options `kinds` chained for the call
    /// (see [`KindDistanceOptions`]); a value out of range is `TM_ERROR_INVALID_ARGUMENT` with the
    /// library's message.
    pub fn distance_with(
        &self,
        other: &Signature,
        options: Option<&DistanceOptions>,
        kinds: &KindDistanceOptions,
    ) -> Result<f64> {
        let mut d = 0.0;
        let status = with_distance_chain(options, kinds, |o| unsafe {
            sys::tm_signature_distance(self.ctx.raw(), self.ptr, other.ptr, o, &mut d)
        });
        self.ctx.check(status)?;
        Ok(d)
    }

    /// The distance and the flow realising it, largest masses first.
    pub fn match_with(&self, other: &Signature, options: Option<&DistanceOptions>) -> Result<(f64, Vec<Flow>)> {
        self.match_with_kinds(other, options, &KindDistanceOptions::default())
    }

    /// As [`Signature::match_with`], with the per-kind distance options `kinds` (see
    /// [`KindDistanceOptions`]).
    pub fn match_with_kinds(
        &self,
        other: &Signature,
        options: Option<&DistanceOptions>,
        kinds: &KindDistanceOptions,
    ) -> Result<(f64, Vec<Flow>)> {
        with_distance_chain(options, kinds, |o| self.match_raw(other, o))
    }

    fn match_raw(&self, other: &Signature, o: *const sys::tm_distance_options) -> Result<(f64, Vec<Flow>)> {
        let (mut count, mut d) = (0usize, 0.0);
        self.ctx.check(unsafe {
            sys::tm_signature_match(
                self.ctx.raw(),
                self.ptr,
                other.ptr,
                o,
                ptr::null_mut(),
                0,
                &mut count,
                &mut d,
            )
        })?;
        let mut flow = vec![
            Flow {
                from: 0,
                to: 0,
                mass: 0.0,
                cost: 0.0
            };
            count
        ];
        self.ctx.check(unsafe {
            sys::tm_signature_match(
                self.ctx.raw(),
                self.ptr,
                other.ptr,
                o,
                flow.as_mut_ptr(),
                count,
                &mut count,
                &mut d,
            )
        })?;
        flow.truncate(count);
        Ok((d, flow))
    }

    pub fn feature_count(&self) -> Result<usize> {
        let mut n = 0;
        self.ctx
            .check(unsafe { sys::tm_signature_feature_count(self.ctx.raw(), self.ptr, &mut n) })?;
        Ok(n)
    }

    pub fn features(&self) -> Result<Vec<Feature>> {
        let n = self.feature_count()?;
        let mut out: Vec<Feature> = vec![unsafe { MaybeUninit::zeroed().assume_init() }; n];
        self.ctx
            .check(unsafe { sys::tm_signature_get_features(self.ctx.raw(), self.ptr, out.as_mut_ptr(), n) })?;
        Ok(out)
    }

    /// The region of every vertex of the described mesh (only for a signature computed here).
    pub fn vertex_regions(&self) -> Result<Vec<u32>> {
        let mut n = 0usize;
        self.ctx
            .check(unsafe { sys::tm_signature_vertex_region_count(self.ctx.raw(), self.ptr, &mut n) })?;
        let mut out = vec![0u32; n];
        let p = if n == 0 { ptr::null_mut() } else { out.as_mut_ptr() };
        self.ctx
            .check(unsafe { sys::tm_signature_get_vertex_regions(self.ctx.raw(), self.ptr, p, n) })?;
        Ok(out)
    }

    /// The self-describing, checksummed bytes ([`Context::signature_from_bytes`] reads them).
    pub fn serialize(&self) -> Result<Vec<u8>> {
        let mut size = 0usize;
        self.ctx
            .check(unsafe { sys::tm_signature_serialize(self.ctx.raw(), self.ptr, ptr::null_mut(), 0, &mut size) })?;
        let mut out = vec![0u8; size];
        self.ctx.check(unsafe {
            sys::tm_signature_serialize(
                self.ctx.raw(),
                self.ptr,
                out.as_mut_ptr() as *mut c_void,
                size,
                &mut size,
            )
        })?;
        out.truncate(size);
        Ok(out)
    }

    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = c_path(path.as_ref())?;
        self.ctx
            .check(unsafe { sys::tm_signature_save(self.ctx.raw(), self.ptr, path.as_ptr()) })
    }
}

// ---------------------------------------------------------------------------------------------
// Index

/// A metric index over BDLA signatures: k-nearest and range queries return exactly a brute-force
/// scan's ids and distances.
pub struct Index {
    ctx: Context,
    ptr: *mut sys::tm_index,
}

// The header: queries "may run from many threads at once on one index; add, add_batch, remove and
// rebuild take a writer lock and may run concurrently with them". The C index synchronises itself,
// so every method takes &self and the handle is Send + Sync.
unsafe impl Send for Index {}
unsafe impl Sync for Index {}

impl Drop for Index {
    fn drop(&mut self) {
        unsafe { sys::tm_index_destroy(self.ptr) }
    }
}

fn query_stats() -> QueryStats {
    let mut s: QueryStats = unsafe { MaybeUninit::zeroed().assume_init() };
    s.struct_size = std::mem::size_of::<QueryStats>() as u32;
    s
}

impl Index {
    /// Adds a copy of the signature under `id` (an error if the id is present).
    pub fn add(&self, id: u64, signature: &Signature) -> Result<()> {
        self.ctx
            .check(unsafe { sys::tm_index_add(self.ctx.raw(), self.ptr, id, signature.ptr) })
    }

    /// Adds every (id, signature) and rebuilds once; all or nothing.
    pub fn add_batch(&self, ids: &[u64], signatures: &[&Signature]) -> Result<()> {
        if ids.len() != signatures.len() {
            return Err(Error::new(
                sys::TM_ERROR_INVALID_ARGUMENT,
                format!("{} ids for {} signatures", ids.len(), signatures.len()),
            ));
        }
        let ptrs: Vec<*const sys::tm_signature> = signatures.iter().map(|s| s.ptr as *const _).collect();
        self.ctx
            .check(unsafe { sys::tm_index_add_batch(self.ctx.raw(), self.ptr, ids.as_ptr(), ptrs.as_ptr(), ids.len()) })
    }

    pub fn remove(&self, id: u64) -> Result<()> {
        self.ctx
            .check(unsafe { sys::tm_index_remove(self.ctx.raw(), self.ptr, id) })
    }

    pub fn rebuild(&self) -> Result<()> {
        self.ctx
            .check(unsafe { sys::tm_index_rebuild(self.ctx.raw(), self.ptr) })
    }

    /// Recomputes every distance the tree stores from the signatures: an error with status
    /// `TM_ERROR_CORRUPT_DATA` names the first that disagrees. For indexes from untrusted sources
    /// (the saved form's checksum catches corruption, not a file rewritten with a fresh checksum).
    pub fn verify(&self) -> Result<()> {
        self.ctx
            .check(unsafe { sys::tm_index_verify(self.ctx.raw(), self.ptr) })
    }

    pub fn len(&self) -> Result<usize> {
        let mut n = 0;
        self.ctx
            .check(unsafe { sys::tm_index_size(self.ctx.raw(), self.ptr, &mut n) })?;
        Ok(n)
    }

    pub fn is_empty(&self) -> Result<bool> {
        Ok(self.len()? == 0)
    }

    pub fn contains(&self, id: u64) -> Result<bool> {
        let mut c = 0;
        self.ctx
            .check(unsafe { sys::tm_index_contains(self.ctx.raw(), self.ptr, id, &mut c) })?;
        Ok(c != 0)
    }

    /// The live ids, ascending.
    pub fn ids(&self) -> Result<Vec<u64>> {
        loop {
            let mut n = 0usize;
            self.ctx
                .check(unsafe { sys::tm_index_ids(self.ctx.raw(), self.ptr, ptr::null_mut(), 0, &mut n) })?;
            let mut out = vec![0u64; n];
            let p = if n == 0 { ptr::null_mut() } else { out.as_mut_ptr() };
            match self
                .ctx
                .check(unsafe { sys::tm_index_ids(self.ctx.raw(), self.ptr, p, n, &mut n) })
            {
                Ok(()) => {
                    out.truncate(n);
                    return Ok(out);
                }
                // grown by another thread between the two calls
                Err(e) if e.status == sys::TM_ERROR_BUFFER_TOO_SMALL => continue,
                Err(e) => return Err(e),
            }
        }
    }

    pub fn set_label(&self, id: u64, label: &str) -> Result<()> {
        let label = CString::new(label)
            .map_err(|_| Error::new(sys::TM_ERROR_INVALID_ARGUMENT, "the label contains a NUL byte"))?;
        self.ctx
            .check(unsafe { sys::tm_index_set_label(self.ctx.raw(), self.ptr, id, label.as_ptr()) })
    }

    pub fn label(&self, id: u64) -> Result<String> {
        let mut size = 0usize;
        self.ctx
            .check(unsafe { sys::tm_index_get_label(self.ctx.raw(), self.ptr, id, ptr::null_mut(), 0, &mut size) })?;
        let mut buf = vec![0u8; size.max(1)];
        self.ctx.check(unsafe {
            sys::tm_index_get_label(
                self.ctx.raw(),
                self.ptr,
                id,
                buf.as_mut_ptr() as *mut c_char,
                buf.len(),
                &mut size,
            )
        })?;
        let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
        Ok(String::from_utf8_lossy(&buf[..end]).into_owned())
    }

    /// The k nearest entries, nearest first (ties by id), and what the query cost.
    pub fn knn(&self, query: &Signature, k: usize) -> Result<(Vec<Hit>, QueryStats)> {
        let mut out = vec![Hit { id: 0, distance: 0.0 }; k];
        let (mut count, mut stats) = (0usize, query_stats());
        let p = if k == 0 { ptr::null_mut() } else { out.as_mut_ptr() };
        self.ctx.check(unsafe {
            sys::tm_index_knn(self.ctx.raw(), self.ptr, query.ptr, k, p, k, &mut count, &mut stats)
        })?;
        out.truncate(count);
        Ok((out, stats))
    }

    /// Every entry within `radius`, nearest first.
    pub fn range(&self, query: &Signature, radius: f64) -> Result<(Vec<Hit>, QueryStats)> {
        let mut capacity = self.len()?;
        loop {
            let mut out = vec![Hit { id: 0, distance: 0.0 }; capacity.max(1)];
            let (mut count, mut stats) = (0usize, query_stats());
            let status = unsafe {
                sys::tm_index_range(
                    self.ctx.raw(),
                    self.ptr,
                    query.ptr,
                    radius,
                    out.as_mut_ptr(),
                    capacity,
                    &mut count,
                    &mut stats,
                )
            };
            match self.ctx.check(status) {
                Ok(()) => {
                    out.truncate(count);
                    return Ok((out, stats));
                }
                Err(e) if e.status == sys::TM_ERROR_BUFFER_TOO_SMALL && count > capacity => capacity = count,
                Err(e) => return Err(e),
            }
        }
    }

    /// Describes the mesh, then [`Index::knn`].
    pub fn query_mesh(&self, mesh: &Mesh, describe: &DescribeOptions, k: usize) -> Result<(Vec<Hit>, QueryStats)> {
        self.query_mesh_with(mesh, describe, &KindOptions::default(), k)
    }

    /// As [`Index::query_mesh`], describing with the per-kind options `kinds` (see [`KindOptions`]).
    pub fn query_mesh_with(
        &self,
        mesh: &Mesh,
        describe: &DescribeOptions,
        kinds: &KindOptions,
        k: usize,
    ) -> Result<(Vec<Hit>, QueryStats)> {
        let mut out = vec![Hit { id: 0, distance: 0.0 }; k.max(1)];
        let (mut count, mut stats) = (0usize, query_stats());
        self.ctx.check(with_chain(describe, kinds, |o| {
            o.progress = None;
            unsafe {
                sys::tm_index_query_mesh(
                    self.ctx.raw(),
                    self.ptr,
                    mesh.ptr,
                    o,
                    k,
                    out.as_mut_ptr(),
                    k,
                    &mut count,
                    &mut stats,
                )
            }
        }))?;
        out.truncate(count);
        Ok((out, stats))
    }

    pub fn serialize(&self) -> Result<Vec<u8>> {
        let mut size = 0usize;
        self.ctx
            .check(unsafe { sys::tm_index_serialize(self.ctx.raw(), self.ptr, ptr::null_mut(), 0, &mut size) })?;
        let mut out = vec![0u8; size];
        self.ctx.check(unsafe {
            sys::tm_index_serialize(
                self.ctx.raw(),
                self.ptr,
                out.as_mut_ptr() as *mut c_void,
                size,
                &mut size,
            )
        })?;
        out.truncate(size);
        Ok(out)
    }

    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = c_path(path.as_ref())?;
        self.ctx
            .check(unsafe { sys::tm_index_save(self.ctx.raw(), self.ptr, path.as_ptr()) })
    }
}
