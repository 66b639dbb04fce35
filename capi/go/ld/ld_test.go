package ld

import (
	"errors"
	"math"
	"reflect"
	"strings"
	"sync"
	"testing"
)

// render draws dark windows on a light facade, straight in the corrected plane, seen through the
// one-parameter division model of parameter p about the image centre (3x3 supersampling).
func render(p float64, w, h, pitchX, pitchY int) Image {
	img := NewImage(w, h, 1, Depth8U)
	cx, cy := float64(w-1)/2, float64(h-1)/2
	k1 := -p / ((1 + p) * (cx*cx + cy*cy))
	for y := 0; y < h; y++ {
		for x := 0; x < w; x++ {
			acc := 0.0
			for sy := -1; sy <= 1; sy++ {
				for sx := -1; sx <= 1; sx++ {
					dx, dy := float64(x)+float64(sx)/3-cx, float64(y)+float64(sy)/3-cy
					g := 1 / (1 + k1*(dx*dx+dy*dy))
					u, v := dx*g+1000, dy*g+1000
					in := math.Mod(u, float64(pitchX)) < 0.6*float64(pitchX) && math.Mod(v, float64(pitchY)) < 0.6*float64(pitchY)
					if in {
						acc += 50
					} else {
						acc += 205
					}
				}
			}
			img.Data[y*img.Stride+x] = byte(acc/9 + 0.5)
		}
	}
	return img
}

func TestVersionAndDefaults(t *testing.T) {
	if !strings.HasPrefix(Version(), "0.") {
		t.Fatalf("version %q", Version())
	}
	d := DefaultParams()
	if d.CannySigma != 2 || d.CannyLow != 0.7 || d.CannyHigh != 0.8 || d.MaxDistance != 3 || d.MaxAngle != 2 ||
		d.MaxLines != 30 || d.AngleStep != 0.1 || d.DistanceStep != 1 || d.PMin != 0 || d.PMax != 3 ||
		d.PStep != 0.1 || d.MinLength != 5 || d.MinAngleSep != 2 || d.MinDistanceSep != 20 || !d.FastSearch ||
		!d.SubpixelEdges || d.NewtonTolerance != 1e-8 || d.RefineTolerance != 1e-8 || !d.ExtendStrongLenses ||
		!d.ReduceLargeImages {
		t.Fatalf("defaults are not the paper's: %+v", d)
	}
}

// TestParamsCoverEveryParameterOfTheLibrary checks the binding against the library's table of
// parameters (ld_param_describe): every field has a Params field tagged with its name, with the
// library's default, which toC copies to the library's offset; and Params has no other field.
func TestParamsCoverEveryParameterOfTheLibrary(t *testing.T) {
	infos, err := ParamInfos()
	if err != nil || len(infos) < 24 {
		t.Fatalf("ParamInfos: %d, %v", len(infos), err)
	}
	byTag := map[string]reflect.StructField{}
	pt := reflect.TypeOf(Params{})
	for i := 0; i < pt.NumField(); i++ {
		byTag[pt.Field(i).Tag.Get("ld")] = pt.Field(i)
	}
	d := DefaultParams()
	seen := map[string]bool{}
	end := uintptr(0)
	for _, info := range infos {
		f, ok := byTag[info.Name]
		if !ok {
			t.Errorf("Params has no field tagged ld:%q (%s)", info.Name, info.Help)
			continue
		}
		seen[info.Name] = true
		wantKind := map[string]reflect.Kind{"double": reflect.Float64, "int": reflect.Int, "enum": reflect.Int,
			"bool": reflect.Bool}[info.Type]
		if f.Type.Kind() != wantKind {
			t.Errorf("Params.%s is a %s, the library's %s a %s", f.Name, f.Type.Kind(), info.Name, info.Type)
			continue
		}
		// the default, then a changed value, must reach the library's field at its offset
		p := d
		v := reflect.ValueOf(&p).Elem().FieldByIndex(f.Index)
		for round := 0; round < 2; round++ {
			var got float64
			switch wantKind {
			case reflect.Float64:
				got = v.Float()
			case reflect.Int:
				got = float64(v.Int())
			default:
				got = 0
				if v.Bool() {
					got = 1
				}
			}
			if round == 0 && got != info.Default {
				t.Errorf("DefaultParams().%s = %v, the library's default %v", f.Name, got, info.Default)
			}
			if c := p.cValue(info.Offset, info.Type == "double"); c != got {
				t.Errorf("toC puts %v at %s's offset for Params.%s = %v", c, info.Name, f.Name, got)
			}
			switch wantKind {
			case reflect.Float64:
				v.SetFloat(v.Float()*2 + 1)
			case reflect.Int:
				v.SetInt(v.Int() + 1)
			default:
				v.SetBool(!v.Bool())
			}
		}
		size := uintptr(4)
		if info.Type == "double" {
			size = 8
		}
		if info.Offset+size > end {
			end = info.Offset + size
		}
	}
	for tag, f := range byTag {
		if !seen[tag] {
			t.Errorf("Params.%s (ld:%q) is no parameter of the library", f.Name, tag)
		}
	}
	if cParamsSize() < end || cParamsSize()-end >= 8 {
		t.Errorf("ld_params is %d bytes, its last described field ends at %d", cParamsSize(), end)
	}
	p := DefaultParams()
	p.RefineTolerance = -1
	if _, err := Estimate(render(0, 64, 48, 20, 16), &p); !errors.Is(err, ErrOutOfRange) ||
		!strings.Contains(err.Error(), "params->refine_tolerance") {
		t.Errorf("refine_tolerance = -1: %v", err)
	}
}

func TestEstimateRecoversP(t *testing.T) {
	for _, p := range []float64{0.5, 1.0} {
		img := render(p, 320, 240, 44, 36)
		r, err := Estimate(img, nil)
		if err != nil {
			t.Fatal(err)
		}
		if math.Abs(r.Model.P-p) > 0.05 {
			t.Errorf("p = %g, want %g", r.Model.P, p)
		}
		if r.Report.NumLines != len(r.Lines) || len(r.PValues) != 31 || len(r.Scores) != 31 {
			t.Errorf("inconsistent result: %d lines vs %d, %d p values", r.Report.NumLines, len(r.Lines), len(r.PValues))
		}
		total := 0
		for _, l := range r.Lines {
			total += len(l.Points) / 2
		}
		if total != r.Report.NumPoints {
			t.Errorf("%d points in the lines, report says %d", total, r.Report.NumPoints)
		}
		// How far to trust it: a clean scene is reliable, its true error within 3 PStd.
		if r.Report.PStd <= 0 || r.Report.CornerPx <= 0 || math.Abs(r.Model.P-p) > math.Max(3*r.Report.PStd, 0.01) {
			t.Errorf("p = %g +- %g (corner %g px), want %g", r.Model.P, r.Report.PStd, r.Report.CornerPx, p)
		}
		if r.Report.FittedModel != 0 || r.Report.RefinedBy != 0 || r.Report.PSearchedMax < 3 {
			t.Errorf("fitted model %d, refined by %d, searched up to %g", r.Report.FittedModel, r.Report.RefinedBy,
				r.Report.PSearchedMax)
		}
	}
}

func TestErrors(t *testing.T) {
	flat := NewImage(160, 120, 1, Depth8U)
	for i := range flat.Data {
		flat.Data[i] = 99
	}
	_, err := Estimate(flat, nil)
	if !errors.Is(err, ErrNoLines) || !strings.Contains(err.Error(), "no lines found") {
		t.Errorf("uniform image: %v", err)
	}
	img := render(0, 64, 48, 20, 16)
	p := DefaultParams()
	p.PStep = 0
	_, err = Estimate(img, &p)
	if !errors.Is(err, ErrOutOfRange) || !strings.Contains(err.Error(), "params->p_step") {
		t.Errorf("p_step = 0: %v", err)
	}
	p = DefaultParams()
	p.CannySigma = math.NaN()
	_, err = Estimate(img, &p)
	if !errors.Is(err, ErrInvalidArgument) || !strings.Contains(err.Error(), "params->canny_sigma") {
		t.Errorf("NaN sigma: %v", err)
	}
	bad := img
	bad.Stride = 10
	_, err = Estimate(bad, nil)
	if !errors.Is(err, ErrBadSize) || !strings.Contains(err.Error(), "image->stride") {
		t.Errorf("short stride: %v", err)
	}
	bad = img
	bad.Data = bad.Data[:100]
	_, err = Estimate(bad, nil)
	var e *Error
	if !errors.As(err, &e) || e.Status != StatusBufferTooSmall || !strings.Contains(e.Message, "image->size") {
		t.Errorf("short buffer: %v", err)
	}
	bad = img
	bad.Data = nil
	if _, err = Estimate(bad, nil); err == nil || !strings.Contains(err.Error(), "image->data is NULL") {
		t.Errorf("nil data: %v", err)
	}
	bad = img
	bad.Channels = 2
	if _, err = Estimate(bad, nil); !errors.Is(err, ErrUnsupported) {
		t.Errorf("2 channels: %v", err)
	}
	if _, err = ModelFromP(-0.5, 10, 10); !errors.Is(err, ErrOutOfRange) {
		t.Errorf("p = -0.5: %v", err)
	}
	if StatusNoLines.String() != "LD_ERROR_NO_LINES" {
		t.Errorf("status name %q", StatusNoLines.String())
	}
}

func TestUndistortAndUndistorter(t *testing.T) {
	img := render(1.0, 320, 240, 44, 36)
	m, err := ModelFromP(1.0, 320, 240)
	if err != nil {
		t.Fatal(err)
	}
	out := NewImage(320, 240, 1, Depth8U)
	if err := Undistort(img, out, m, nil); err != nil {
		t.Fatal(err)
	}
	u, err := NewUndistorter(m, 320, 240, nil)
	if err != nil {
		t.Fatal(err)
	}
	defer u.Close()
	var wg sync.WaitGroup
	mismatch := make([]int, 4)
	for g := 0; g < 4; g++ {
		wg.Add(1)
		go func(g int) {
			defer wg.Done()
			frame := NewImage(320, 240, 1, Depth8U)
			if err := u.Apply(img, frame); err != nil {
				mismatch[g] = -1
				return
			}
			for i := range frame.Data {
				if frame.Data[i] != out.Data[i] {
					mismatch[g]++
				}
			}
		}(g)
	}
	wg.Wait()
	for g, n := range mismatch {
		if n != 0 {
			t.Errorf("goroutine %d: %d pixels differ from Undistort", g, n)
		}
	}
	small := NewImage(100, 100, 1, Depth8U)
	if err := u.Apply(img, small); !errors.Is(err, ErrBadSize) || !strings.Contains(err.Error(), "dst is 100 x 100") {
		t.Errorf("wrong dst: %v", err)
	}
	u.Close()
	if err := u.Apply(img, out); err == nil {
		t.Error("Apply after Close succeeded")
	}
	opts := DefaultUndistortOptions()
	opts.Alpha = 2
	if err := Undistort(img, out, m, &opts); !errors.Is(err, ErrOutOfRange) || !strings.Contains(err.Error(), "options->alpha") {
		t.Errorf("alpha = 2: %v", err)
	}
}

func TestPoints(t *testing.T) {
	m, _ := ModelFromP(1.5, 640, 480)
	pts := []float64{0, 0, 639, 479, 320, 10}
	u, err := UndistortPoints(m, pts)
	if err != nil {
		t.Fatal(err)
	}
	back, err := DistortPoints(m, u)
	if err != nil {
		t.Fatal(err)
	}
	for i := range pts {
		if math.Abs(back[i]-pts[i]) > 1e-9 {
			t.Errorf("round trip %d: %g != %g", i, back[i], pts[i])
		}
	}
	if _, err := UndistortPoints(m, []float64{1}); err == nil {
		t.Error("odd length accepted")
	}
	bad := m
	bad.K1 = math.Inf(1)
	if _, err := UndistortPoints(bad, pts); !errors.Is(err, ErrInvalidArgument) || !strings.Contains(err.Error(), "model->k1") {
		t.Errorf("infinite k1: %v", err)
	}
}

func TestConcurrentEstimatesMatchSerial(t *testing.T) {
	imgs := []Image{render(0.3, 200, 150, 40, 30), render(0.9, 200, 150, 36, 32), render(1.4, 200, 150, 42, 28),
		render(0.6, 200, 150, 38, 34)}
	p := DefaultParams()
	p.PMax = 2
	serial := make([]*Result, len(imgs))
	for i, img := range imgs {
		r, err := Estimate(img, &p)
		if err != nil {
			t.Fatal(err)
		}
		serial[i] = r
	}
	parallel := make([]*Result, len(imgs))
	var wg sync.WaitGroup
	for i := range imgs {
		wg.Add(1)
		go func(i int) {
			defer wg.Done()
			parallel[i], _ = Estimate(imgs[i], &p)
		}(i)
	}
	wg.Wait()
	for i := range imgs {
		if parallel[i] == nil || parallel[i].Model != serial[i].Model || parallel[i].Report.NumPoints != serial[i].Report.NumPoints {
			t.Errorf("image %d: parallel result differs from serial", i)
		}
	}
}
