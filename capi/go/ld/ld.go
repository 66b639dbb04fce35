// Package ld binds ld's C API (libld_c): automatic radial lens distortion correction from one
// photograph with the one-parameter division model (Aleman-Flores, Alvarez, Gomez and
// Santana-Cedres, IPOL 2014).
//
// The flags come from pkg-config (package ld-c): set PKG_CONFIG_PATH to <prefix>/lib/pkgconfig of
// an installed ld, or to <build>/capi/pkgconfig of a build tree (its ld-c-uninstalled.pc points at
// the sources' header and the build's library). See doc/capi.md, "Go". Images are Go byte slices described by Image; they
// are passed to C for the duration of a call only, never retained. Estimate copies everything it
// returns into Go memory, so a Result needs no release; an Undistorter holds C memory, released by
// Close (or, as a safety net, by a finalizer).
//
// All functions are safe for concurrent use; one Undistorter may serve several goroutines at once
// (Close excepted).
package ld

/*
#cgo pkg-config: ld-c
#include <stdlib.h>
#include <ld/ld.h>

// The image views are built here, on the C side, from scalar arguments: a Go struct holding the
// Go pointer to the pixels could not be passed to C under cgo's pointer rules.
static ld_image go_ld_view(void* data, size_t size, int w, int h, ptrdiff_t stride, int ch, int depth) {
	ld_image v;
	v.struct_size = sizeof v;
	v.data = data;
	v.size = size;
	v.width = w;
	v.height = h;
	v.stride = stride;
	v.channels = ch;
	v.depth = depth;
	return v;
}

static ld_status go_ld_estimate(void* data, size_t size, int w, int h, ptrdiff_t stride, int ch, int depth,
                                const ld_params* params, ld_result** result) {
	ld_image v = go_ld_view(data, size, w, h, stride, ch, depth);
	return ld_estimate(&v, params, NULL, NULL, result);
}

static ld_status go_ld_undistort(void* sdata, size_t ssize, int sw, int sh, ptrdiff_t sstride, int sch, int sdepth,
                                 void* ddata, size_t dsize, int dw, int dh, ptrdiff_t dstride, int dch, int ddepth,
                                 const ld_model* model, const ld_undistort_options* options) {
	ld_image s = go_ld_view(sdata, ssize, sw, sh, sstride, sch, sdepth);
	ld_image d = go_ld_view(ddata, dsize, dw, dh, dstride, dch, ddepth);
	return ld_undistort(&s, &d, model, options);
}

static ld_status go_ld_apply(const ld_undistorter* u,
                             void* sdata, size_t ssize, int sw, int sh, ptrdiff_t sstride, int sch, int sdepth,
                             void* ddata, size_t dsize, int dw, int dh, ptrdiff_t dstride, int dch, int ddepth) {
	ld_image s = go_ld_view(sdata, ssize, sw, sh, sstride, sch, sdepth);
	ld_image d = go_ld_view(ddata, dsize, dw, dh, dstride, dch, ddepth);
	return ld_undistorter_apply(u, &s, &d);
}
*/
import "C"

import (
	"fmt"
	"runtime"
	"strings"
	"sync"
	"unsafe"
)

// Status is a C ld_status.
type Status int

// The statuses of ld.h.
const (
	StatusOK                Status = C.LD_OK
	StatusNullArgument      Status = C.LD_ERROR_NULL_ARGUMENT
	StatusInvalidArgument   Status = C.LD_ERROR_INVALID_ARGUMENT
	StatusOutOfRange        Status = C.LD_ERROR_OUT_OF_RANGE
	StatusBadSize           Status = C.LD_ERROR_BAD_SIZE
	StatusUnsupportedFormat Status = C.LD_ERROR_UNSUPPORTED_FORMAT
	StatusNoLines           Status = C.LD_ERROR_NO_LINES
	StatusNotImplemented    Status = C.LD_ERROR_NOT_IMPLEMENTED
	StatusStructSize        Status = C.LD_ERROR_STRUCT_SIZE
	StatusBufferTooSmall    Status = C.LD_ERROR_BUFFER_TOO_SMALL
	StatusOutOfMemory       Status = C.LD_ERROR_OUT_OF_MEMORY
	StatusInternal          Status = C.LD_ERROR_INTERNAL
)

// String is the C name of the status, e.g. "LD_ERROR_NO_LINES".
func (s Status) String() string { return C.GoString(C.ld_status_string(C.ld_status(s))) }

// Error is a failed call: its status and the library's message, which names the bad argument.
type Error struct {
	Status  Status
	Message string
}

func (e *Error) Error() string { return e.Status.String() + ": " + e.Message }

// Is makes errors.Is(err, ld.ErrNoLines) and the like match on the status.
func (e *Error) Is(target error) bool {
	t, ok := target.(*Error)
	return ok && t.Status == e.Status && t.Message == ""
}

// Sentinels for errors.Is.
var (
	ErrNoLines         = &Error{Status: StatusNoLines}
	ErrInvalidArgument = &Error{Status: StatusInvalidArgument}
	ErrOutOfRange      = &Error{Status: StatusOutOfRange}
	ErrBadSize         = &Error{Status: StatusBadSize}
	ErrUnsupported     = &Error{Status: StatusUnsupportedFormat}
)

// check turns a status into an error. The message is thread-local in C, so the goroutine must
// still be on the thread that made the call: callers lock it (see call).
func check(s C.ld_status) error {
	if s == C.LD_OK {
		return nil
	}
	return &Error{Status: Status(s), Message: C.GoString(C.ld_last_error_message())}
}

// call runs f, which makes one C call, on a locked OS thread, so that ld_last_error_message reads
// the message of that call and not of another goroutine's on the same thread.
func call(f func() C.ld_status) error {
	runtime.LockOSThread()
	defer runtime.UnlockOSThread()
	return check(f())
}

// Version is the loaded library's version, e.g. "0.1.0".
func Version() string {
	v := int(C.ld_version())
	return fmt.Sprintf("%d.%d.%d", v/10000, v/100%100, v%100)
}

// Depth of the samples of an Image.
type Depth int

// Sample types ld takes.
const (
	Depth8U  Depth = C.LD_DEPTH_8U
	Depth16U Depth = C.LD_DEPTH_16U
	Depth32F Depth = C.LD_DEPTH_32F
)

func (d Depth) bytes() int {
	switch d {
	case Depth16U:
		return 2
	case Depth32F:
		return 4
	}
	return 1
}

// Image describes pixels in Data: pixel (x, y), channel c is at byte y*Stride + (x*Channels+c)*sample
// size. Channels are 1 (gray), 3 (BGR) or 4 (BGRA); 16-bit and float samples are native-endian.
type Image struct {
	Width, Height, Stride, Channels int
	Depth                           Depth
	Data                            []byte
}

// NewImage allocates a zeroed image with packed rows.
func NewImage(width, height, channels int, depth Depth) Image {
	stride := width * channels * depth.bytes()
	if width <= 0 || height <= 0 || channels <= 0 {
		return Image{Width: width, Height: height, Channels: channels, Depth: depth, Stride: stride}
	}
	return Image{Width: width, Height: height, Stride: stride, Channels: channels, Depth: depth,
		Data: make([]byte, stride*height)}
}

// view gives the C arguments of an image. An empty Data passes NULL, which the library reports.
func (im *Image) view() (unsafe.Pointer, C.size_t, C.int, C.int, C.ptrdiff_t, C.int, C.int) {
	var p unsafe.Pointer
	if len(im.Data) > 0 {
		p = unsafe.Pointer(&im.Data[0])
	}
	return p, C.size_t(len(im.Data)), C.int(im.Width), C.int(im.Height), C.ptrdiff_t(im.Stride),
		C.int(im.Channels), C.int(im.Depth)
}

// Params are every estimation parameter (ld_params); DefaultParams gives the paper's values. The
// tag of each field names its ld_params field, as ParamInfos describes it (the tests check that
// every parameter of the library has its field here).
type Params struct {
	// stage 1: Canny edges
	CannySigma    float64 `ld:"canny_sigma"`
	CannyLow      float64 `ld:"canny_low"`
	CannyHigh     float64 `ld:"canny_high"`
	SubpixelEdges bool    `ld:"subpixel_edges"`
	// a photo with a diagonal over 1621 px estimated halved (the method's pixel constants)
	ReduceLargeImages bool `ld:"reduce_large_images"`
	// stage 2: improved Hough transform
	MaxDistance    float64 `ld:"max_distance"`
	MaxAngle       float64 `ld:"max_angle"`
	MaxLines       int     `ld:"max_lines"`
	AngleStep      float64 `ld:"angle_step"`
	DistanceStep   float64 `ld:"distance_step"`
	PMin           float64 `ld:"p_min"`
	PMax           float64 `ld:"p_max"`
	PStep          float64 `ld:"p_step"`
	MinLength      int     `ld:"min_length"`
	MinAngleSep    float64 `ld:"min_angle_sep"`
	MinDistanceSep float64 `ld:"min_distance_sep"`
	FastSearch     bool    `ld:"fast_search"`
	// stage 3: refinement
	RefineMethod        int     `ld:"refine_method"`
	Model               int     `ld:"model"`
	ExtendStrongLenses  bool    `ld:"extend_strong_lenses"` // with Model k1: k2 and the centre too for strong lenses
	NewtonStep          float64 `ld:"newton_step"`
	NewtonTolerance     float64 `ld:"newton_tolerance"`
	RefineTolerance     float64 `ld:"refine_tolerance"` // Ceres's (NewtonTolerance is Newton's)
	MaxIterations       int     `ld:"max_iterations"`
	CrossCheckTolerance float64 `ld:"cross_check_tolerance"`
}

var (
	defaultsOnce sync.Once
	defaults     Params
)

func cBool(b bool) C.int {
	if b {
		return 1
	}
	return 0
}

// DefaultParams are the paper's defaults (Tables 2 and 3), as the library sets them.
func DefaultParams() Params {
	defaultsOnce.Do(func() {
		var c C.ld_params
		c.struct_size = C.size_t(unsafe.Sizeof(c))
		if err := call(func() C.ld_status { return C.ld_params_init(&c) }); err != nil {
			panic(err) // only a library/header mismatch gets here
		}
		defaults = Params{
			CannySigma: float64(c.canny_sigma), CannyLow: float64(c.canny_low), CannyHigh: float64(c.canny_high),
			SubpixelEdges: c.subpixel_edges != 0, ReduceLargeImages: c.reduce_large_images != 0,
			MaxDistance: float64(c.max_distance), MaxAngle: float64(c.max_angle), MaxLines: int(c.max_lines),
			AngleStep: float64(c.angle_step), DistanceStep: float64(c.distance_step),
			PMin: float64(c.p_min), PMax: float64(c.p_max), PStep: float64(c.p_step), MinLength: int(c.min_length),
			MinAngleSep: float64(c.min_angle_sep), MinDistanceSep: float64(c.min_distance_sep),
			FastSearch: c.fast_search != 0, RefineMethod: int(c.refine_method), Model: int(c.model),
			ExtendStrongLenses: c.extend_strong_lenses != 0, NewtonStep: float64(c.newton_step),
			NewtonTolerance: float64(c.newton_tolerance), RefineTolerance: float64(c.refine_tolerance),
			MaxIterations: int(c.max_iterations), CrossCheckTolerance: float64(c.cross_check_tolerance),
		}
	})
	return defaults
}

func (p *Params) toC() C.ld_params {
	var c C.ld_params
	c.struct_size = C.size_t(unsafe.Sizeof(c))
	c.canny_sigma, c.canny_low, c.canny_high = C.double(p.CannySigma), C.double(p.CannyLow), C.double(p.CannyHigh)
	c.subpixel_edges = cBool(p.SubpixelEdges)
	c.reduce_large_images = cBool(p.ReduceLargeImages)
	c.max_distance, c.max_angle, c.max_lines = C.double(p.MaxDistance), C.double(p.MaxAngle), C.int(p.MaxLines)
	c.angle_step, c.distance_step = C.double(p.AngleStep), C.double(p.DistanceStep)
	c.p_min, c.p_max, c.p_step, c.min_length = C.double(p.PMin), C.double(p.PMax), C.double(p.PStep), C.int(p.MinLength)
	c.min_angle_sep, c.min_distance_sep = C.double(p.MinAngleSep), C.double(p.MinDistanceSep)
	c.fast_search = cBool(p.FastSearch)
	c.refine_method, c.model = C.int(p.RefineMethod), C.int(p.Model)
	c.extend_strong_lenses = cBool(p.ExtendStrongLenses)
	c.newton_step, c.newton_tolerance = C.double(p.NewtonStep), C.double(p.NewtonTolerance)
	c.refine_tolerance = C.double(p.RefineTolerance)
	c.max_iterations, c.cross_check_tolerance = C.int(p.MaxIterations), C.double(p.CrossCheckTolerance)
	return c
}

// ParamInfo describes one field of ld_params as the library's table of parameters does
// (ld_param_describe): the same table the C++ library and ld_correct use.
type ParamInfo struct {
	Name         string   // the field of ld_params (the ld tag of its Params field), e.g. "canny_sigma"
	CLIFlag      string   // ld_correct's option without "--"; for a bool, the switch that turns it off
	CxxName      string   // the field of cv::ld::EstimationParams
	Offset       uintptr  // offsetof(ld_params, Name)
	Type         string   // "double", "int", "bool" or "enum"
	Stage        string   // "edges", "hough" or "refinement"
	Default      float64  // what DefaultParams gives (a bool: 0 or 1)
	Min, Max     float64  // valid range (+-Inf: unbounded); rules between parameters come on top
	MinExclusive bool     // Min itself is invalid
	MaxExclusive bool     // Max itself is invalid
	Choices      []string // an enum's value names, for 0, 1, ...
	Help         string
}

// ParamInfos describes every estimation parameter the library knows, in the order of its table.
func ParamInfos() ([]ParamInfo, error) {
	types := []string{"double", "int", "bool", "enum"}
	stages := []string{"edges", "hough", "refinement"}
	name := func(names []string, i C.int) string {
		if i >= 0 && int(i) < len(names) {
			return names[i]
		}
		return fmt.Sprint(int(i))
	}
	n := int(C.ld_param_count())
	out := make([]ParamInfo, 0, n)
	for i := 0; i < n; i++ {
		var c C.ld_param_info
		c.struct_size = C.size_t(unsafe.Sizeof(c))
		if err := call(func() C.ld_status { return C.ld_param_describe(C.size_t(i), &c) }); err != nil {
			return nil, err
		}
		info := ParamInfo{
			Name: C.GoString(c.name), CLIFlag: C.GoString(c.cli_flag), CxxName: C.GoString(c.cxx_name),
			Offset: uintptr(c.offset), Type: name(types, c._type), Stage: name(stages, c.stage),
			Default: float64(c.default_value), Min: float64(c.min_value), Max: float64(c.max_value),
			MinExclusive: c.min_exclusive != 0, MaxExclusive: c.max_exclusive != 0, Help: C.GoString(c.help),
		}
		if choices := C.GoString(c.choices); choices != "" {
			info.Choices = strings.Split(choices, "|")
		}
		out = append(out, info)
	}
	return out, nil
}

// cValue is the value toC gives the ld_params field at offset (of a double field when double, an
// int one otherwise): what the tests compare with the Params field of the same name.
func (p *Params) cValue(offset uintptr, double bool) float64 {
	c := p.toC()
	at := unsafe.Add(unsafe.Pointer(&c), offset)
	if double {
		return float64(*(*C.double)(at))
	}
	return float64(*(*C.int)(at))
}

// cParamsSize is sizeof(ld_params) as the binding's header declares it.
func cParamsSize() uintptr { return unsafe.Sizeof(C.ld_params{}) }

// Model is a division model: x_corrected = c + (x - c) / (1 + K1 r^2 + K2 r^4). P is the
// normalised parameter for the image it was made for (output only).
type Model struct {
	K1, K2, Cx, Cy, P float64
}

func (m Model) toC() C.ld_model {
	var c C.ld_model
	c.struct_size = C.size_t(unsafe.Sizeof(c))
	c.k1, c.k2, c.cx, c.cy, c.p = C.double(m.K1), C.double(m.K2), C.double(m.Cx), C.double(m.Cy), C.double(m.P)
	return c
}

func modelFromC(c *C.ld_model) Model {
	return Model{K1: float64(c.k1), K2: float64(c.k2), Cx: float64(c.cx), Cy: float64(c.cy), P: float64(c.p)}
}

// ModelFromP is the one-parameter model of normalised parameter p (> -0.5) for a width x height
// image, centred on the image centre.
func ModelFromP(p float64, width, height int) (Model, error) {
	var c C.ld_model
	c.struct_size = C.size_t(unsafe.Sizeof(c))
	err := call(func() C.ld_status { return C.ld_model_from_p(C.double(p), C.int(width), C.int(height), &c) })
	return modelFromC(&c), err
}

// Report holds the figures of an estimate (ld_report).
type Report struct {
	Width, Height                                  int
	LinesFound                                     bool
	RMax, P0, P, K1, Cx, Cy, Error0, Error         float64
	NumEdgePoints, NumLines, NumPoints, Iterations int
	Converged                                      bool
	TimeEdgesMs, TimeHoughMs, TimeAssociationMs    float64
	TimeRefineMs, TimeTotalMs                      float64
	// How far to trust the estimate (doc/confidence.md); the reasons are in Result.Warnings.
	RefinedBy   int     // the refine method whose solver produced the model (0 Newton, 1 Ceres)
	FittedModel int     // the model kind returned (0 k1 after a fallback, 1 k1-center, 2 k1k2-center, 3 k1k2)
	PStd        float64 // standard deviation of p
	CornerPx    float64 // what one PStd moves the farthest corner by, px
	Reach       float64 // how far the lines reach, fraction of r_max
	// LineAgreement is 1 when the lines agree as well as their noise allows.
	LineAgreement, LineSpreadP, PeakProminence float64
	PSearchedMin, PSearchedMax                 float64
	AtRangeEnd, Reliable                       bool
	// CenterStdX, CenterStdY (px) and K2Std: standard deviations of the extended models' unknowns.
	CenterStdX, CenterStdY, K2Std float64
	// Kappa = k1 r_max^2, defined for every lens; a circular fisheye (singular circle inside the
	// frame, Kappa <= -1) has no p: P and PStd are NaN. ImageCircleRadius is its image circle (0:
	// none), SearchRadius the radius P0 and the Hough curve's p are about.
	Kappa, KappaStd, ImageCircleRadius, SearchRadius float64
	// ImagePx: what one standard deviation of the model moves the photo's pixels by, RMS over the
	// frame (px); a strong lens's extended model is judged by it.
	ImagePx float64
	// WorkingWidth, WorkingHeight: the size the estimate worked at, the photo's or a large photo
	// halved (ReduceLargeImages); every figure in px is the photo's.
	WorkingWidth, WorkingHeight int
}

// Line is a detected line: cos(Angle) x + sin(Angle) y + Distance = 0 in corrected coordinates
// (Angle in radians), with its edge points in the distorted image as interleaved x, y.
type Line struct {
	Angle, Distance, Votes float64
	Points                 []float64
}

// Result is the outcome of Estimate, copied into Go memory.
type Result struct {
	Model    Model
	Report   Report
	Lines    []Line
	PValues  []float64 // the Hough grid of p
	Scores   []float64 // summed votes of the best lines for each p (Figure 1 of the paper)
	Warnings []string
}

// Estimate finds the division model of a photograph (stages 1-3 of the paper). params nil means
// the defaults. errors.Is(err, ErrNoLines) when the image holds no usable straight line.
func Estimate(img Image, params *Params) (*Result, error) {
	if params == nil {
		d := DefaultParams()
		params = &d
	}
	cp := params.toC()
	var res *C.ld_result
	data, size, w, h, stride, ch, depth := img.view()
	err := call(func() C.ld_status {
		return C.go_ld_estimate(data, size, w, h, stride, ch, depth, &cp, &res)
	})
	runtime.KeepAlive(img.Data)
	if err != nil {
		return nil, err
	}
	defer C.ld_result_destroy(res)
	return copyResult(res)
}

func copyResult(res *C.ld_result) (*Result, error) {
	out := &Result{}
	var m C.ld_model
	m.struct_size = C.size_t(unsafe.Sizeof(m))
	var r C.ld_report
	r.struct_size = C.size_t(unsafe.Sizeof(r))
	if err := call(func() C.ld_status { return C.ld_result_model(res, &m) }); err != nil {
		return nil, err
	}
	if err := call(func() C.ld_status { return C.ld_result_report(res, &r) }); err != nil {
		return nil, err
	}
	out.Model = modelFromC(&m)
	out.Report = Report{
		Width: int(r.width), Height: int(r.height), LinesFound: r.lines_found != 0, RMax: float64(r.r_max),
		P0: float64(r.p0), P: float64(r.p), K1: float64(r.k1), Cx: float64(r.cx), Cy: float64(r.cy),
		Error0: float64(r.error0), Error: float64(r.error), NumEdgePoints: int(r.num_edge_points),
		NumLines: int(r.num_lines), NumPoints: int(r.num_points), Iterations: int(r.iterations),
		Converged: r.converged != 0, TimeEdgesMs: float64(r.time_edges_ms), TimeHoughMs: float64(r.time_hough_ms),
		TimeAssociationMs: float64(r.time_association_ms), TimeRefineMs: float64(r.time_refine_ms),
		TimeTotalMs: float64(r.time_total_ms),
		RefinedBy:   int(r.refined_by), FittedModel: int(r.fitted_model), PStd: float64(r.p_std),
		CornerPx: float64(r.corner_px), Reach: float64(r.reach), LineAgreement: float64(r.line_agreement),
		LineSpreadP: float64(r.line_spread_p), PeakProminence: float64(r.peak_prominence),
		PSearchedMin: float64(r.p_searched_min), PSearchedMax: float64(r.p_searched_max),
		AtRangeEnd: r.at_range_end != 0, Reliable: r.reliable != 0,
		CenterStdX: float64(r.center_std_x), CenterStdY: float64(r.center_std_y), K2Std: float64(r.k2_std),
		Kappa: float64(r.kappa), KappaStd: float64(r.kappa_std), ImageCircleRadius: float64(r.image_circle_radius),
		SearchRadius: float64(r.search_radius), ImagePx: float64(r.image_px),
		WorkingWidth: int(r.working_width), WorkingHeight: int(r.working_height),
	}
	var n C.size_t
	if err := call(func() C.ld_status { return C.ld_result_line_count(res, &n) }); err != nil {
		return nil, err
	}
	for i := C.size_t(0); i < n; i++ {
		var angle, distance, votes C.double
		var np C.size_t
		if err := call(func() C.ld_status { return C.ld_result_line(res, i, &angle, &distance, &votes, &np) }); err != nil {
			return nil, err
		}
		pts := make([]float64, 2*int(np))
		if np > 0 {
			if err := call(func() C.ld_status {
				return C.ld_result_line_points(res, i, (*C.double)(unsafe.Pointer(&pts[0])), np, &np)
			}); err != nil {
				return nil, err
			}
		}
		out.Lines = append(out.Lines, Line{Angle: float64(angle), Distance: float64(distance), Votes: float64(votes),
			Points: pts})
	}
	if err := call(func() C.ld_status { return C.ld_result_scores(res, nil, nil, 0, &n) }); err != nil {
		return nil, err
	}
	out.PValues = make([]float64, int(n))
	out.Scores = make([]float64, int(n))
	if n > 0 {
		if err := call(func() C.ld_status {
			return C.ld_result_scores(res, (*C.double)(unsafe.Pointer(&out.PValues[0])),
				(*C.double)(unsafe.Pointer(&out.Scores[0])), n, &n)
		}); err != nil {
			return nil, err
		}
	}
	if err := call(func() C.ld_status { return C.ld_result_warning_count(res, &n) }); err != nil {
		return nil, err
	}
	for i := C.size_t(0); i < n; i++ {
		var text *C.char
		if err := call(func() C.ld_status { return C.ld_result_warning(res, i, &text) }); err != nil {
			return nil, err
		}
		out.Warnings = append(out.Warnings, C.GoString(text))
	}
	return out, nil
}

// Interpolation of the corrected image.
type Interpolation int

// Interpolations (OpenCV's values).
const (
	Nearest  Interpolation = C.LD_INTERP_NEAREST
	Linear   Interpolation = C.LD_INTERP_LINEAR
	Cubic    Interpolation = C.LD_INTERP_CUBIC
	Lanczos4 Interpolation = C.LD_INTERP_LANCZOS4
)

// UndistortOptions say how the corrected image is made; DefaultUndistortOptions gives the
// library's defaults (the model's own framing, same size, bilinear, black border).
type UndistortOptions struct {
	Alpha                     float64 // <0 model framing; 0 valid pixels only; 1 every input pixel
	OutputWidth, OutputHeight int     // 0: the input's
	Interpolation             Interpolation
	BorderValue               float64
	FovDeg                    float64 // a circular fisheye's field of view, degrees (0: 120)
}

// DefaultUndistortOptions are the library's defaults.
func DefaultUndistortOptions() UndistortOptions {
	var c C.ld_undistort_options
	c.struct_size = C.size_t(unsafe.Sizeof(c))
	if err := call(func() C.ld_status { return C.ld_undistort_options_init(&c) }); err != nil {
		panic(err)
	}
	return UndistortOptions{Alpha: float64(c.alpha), OutputWidth: int(c.output_width),
		OutputHeight: int(c.output_height), Interpolation: Interpolation(c.interpolation),
		BorderValue: float64(c.border_value), FovDeg: float64(c.fov_deg)}
}

func (o *UndistortOptions) toC() C.ld_undistort_options {
	var c C.ld_undistort_options
	c.struct_size = C.size_t(unsafe.Sizeof(c))
	c.alpha, c.output_width, c.output_height = C.double(o.Alpha), C.int(o.OutputWidth), C.int(o.OutputHeight)
	c.interpolation, c.border_value = C.int(o.Interpolation), C.double(o.BorderValue)
	c.fov_deg = C.double(o.FovDeg)
	return c
}

// Undistort corrects src into dst (same channels and depth; the output size). opts nil means the
// defaults.
func Undistort(src, dst Image, m Model, opts *UndistortOptions) error {
	if opts == nil {
		d := DefaultUndistortOptions()
		opts = &d
	}
	cm, co := m.toC(), opts.toC()
	sd, ss, sw, sh, sst, sch, sdp := src.view()
	dd, ds, dw, dh, dst2, dch, ddp := dst.view()
	err := call(func() C.ld_status {
		return C.go_ld_undistort(sd, ss, sw, sh, sst, sch, sdp, dd, ds, dw, dh, dst2, dch, ddp, &cm, &co)
	})
	runtime.KeepAlive(src.Data)
	runtime.KeepAlive(dst.Data)
	return err
}

// Undistorter holds the maps that correct width x height frames with one model.
type Undistorter struct {
	mu                                       sync.RWMutex
	h                                        *C.ld_undistorter
	Width, Height, OutputWidth, OutputHeight int
}

// NewUndistorter computes the maps once; Close releases them.
func NewUndistorter(m Model, width, height int, opts *UndistortOptions) (*Undistorter, error) {
	if opts == nil {
		d := DefaultUndistortOptions()
		opts = &d
	}
	cm, co := m.toC(), opts.toC()
	var h *C.ld_undistorter
	if err := call(func() C.ld_status {
		return C.ld_undistorter_create(&cm, C.int(width), C.int(height), &co, &h)
	}); err != nil {
		return nil, err
	}
	var w, hh, ow, oh C.int
	C.ld_undistorter_size(h, &w, &hh, &ow, &oh)
	u := &Undistorter{h: h, Width: int(w), Height: int(hh), OutputWidth: int(ow), OutputHeight: int(oh)}
	runtime.SetFinalizer(u, (*Undistorter).Close)
	return u, nil
}

// Apply corrects one frame into dst.
func (u *Undistorter) Apply(src, dst Image) error {
	// A read lock: applies run concurrently, Close waits for them.
	u.mu.RLock()
	defer u.mu.RUnlock()
	if u.h == nil {
		return &Error{Status: StatusNullArgument, Message: "ld.Undistorter.Apply: the undistorter is closed"}
	}
	sd, ss, sw, sh, sst, sch, sdp := src.view()
	dd, ds, dw, dh, dst2, dch, ddp := dst.view()
	err := call(func() C.ld_status {
		return C.go_ld_apply(u.h, sd, ss, sw, sh, sst, sch, sdp, dd, ds, dw, dh, dst2, dch, ddp)
	})
	runtime.KeepAlive(src.Data)
	runtime.KeepAlive(dst.Data)
	return err
}

// Close releases the maps; further Apply calls fail. Safe to call twice.
func (u *Undistorter) Close() {
	u.mu.Lock()
	defer u.mu.Unlock()
	if u.h != nil {
		C.ld_undistorter_destroy(u.h)
		u.h = nil
	}
}

func mapPoints(m Model, pts []float64, distort bool) ([]float64, error) {
	if len(pts)%2 != 0 {
		return nil, &Error{Status: StatusInvalidArgument, Message: "points must be interleaved x, y pairs"}
	}
	out := make([]float64, len(pts))
	if len(pts) == 0 {
		return out, nil
	}
	cm := m.toC()
	src := (*C.double)(unsafe.Pointer(&pts[0]))
	dst := (*C.double)(unsafe.Pointer(&out[0]))
	n := C.size_t(len(pts) / 2)
	err := call(func() C.ld_status {
		if distort {
			return C.ld_distort_points(&cm, src, dst, n)
		}
		return C.ld_undistort_points(&cm, src, dst, n)
	})
	return out, err
}

// UndistortPoints corrects distorted points (interleaved x, y).
func UndistortPoints(m Model, pts []float64) ([]float64, error) { return mapPoints(m, pts, false) }

// DistortPoints gives the distorted positions of corrected points; NaN where there is none.
func DistortPoints(m Model, pts []float64) ([]float64, error) { return mapPoints(m, pts, true) }
