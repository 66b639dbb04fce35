// Command ldcorrect-go corrects the lens distortion of a PGM/PPM photograph through ld's C API.
//
//	ldcorrect-go [-o OUTPUT] [-p-max X] [-expect-p P -tolerance T] INPUT.pgm|INPUT.ppm
//
// With -expect-p it fails (exit 3) unless |p - P| <= T: an end-to-end test of the Go binding.
package main

import (
	"bufio"
	"bytes"
	"encoding/json"
	"flag"
	"fmt"
	"math"
	"os"

	"ld.local/capi/go/ld"
)

// readPNM reads binary PGM (P5) or PPM (P6), 8 or 16 bits; colour comes out BGR, 16-bit native.
func readPNM(path string) (ld.Image, error) {
	data, err := os.ReadFile(path)
	if err != nil {
		return ld.Image{}, err
	}
	r := bufio.NewReader(bytes.NewReader(data))
	var magic string
	var w, h, maxval int
	if _, err := fmt.Fscan(r, &magic, &w, &h, &maxval); err != nil || (magic != "P5" && magic != "P6") {
		return ld.Image{}, fmt.Errorf("%s: not a binary PGM/PPM", path)
	}
	if _, err := r.ReadByte(); err != nil || w <= 0 || h <= 0 || maxval <= 0 || maxval > 65535 {
		return ld.Image{}, fmt.Errorf("%s: bad PGM/PPM header", path)
	}
	channels, depth, sample := 1, ld.Depth8U, 1
	if magic == "P6" {
		channels = 3
	}
	if maxval > 255 {
		depth, sample = ld.Depth16U, 2
	}
	img := ld.NewImage(w, h, channels, depth)
	body := make([]byte, len(img.Data))
	if _, err := readFull(r, body); err != nil {
		return ld.Image{}, fmt.Errorf("%s is truncated", path)
	}
	n := w * h * channels
	for i := 0; i < n; i++ {
		// RGB -> BGR, big-endian -> native (little-endian on every platform cgo targets here)
		j := i
		if channels == 3 {
			j = i - i%3 + 2 - i%3
		}
		if sample == 2 {
			img.Data[2*j], img.Data[2*j+1] = body[2*i+1], body[2*i]
		} else {
			img.Data[j] = body[i]
		}
	}
	return img, nil
}

func readFull(r *bufio.Reader, b []byte) (int, error) {
	n := 0
	for n < len(b) {
		m, err := r.Read(b[n:])
		n += m
		if err != nil {
			return n, err
		}
	}
	return n, nil
}

func writePNM(path string, img ld.Image) error {
	magic, maxval, sample := "P5", 255, 1
	if img.Channels == 3 {
		magic = "P6"
	}
	if img.Depth == ld.Depth16U {
		maxval, sample = 65535, 2
	}
	var buf bytes.Buffer
	fmt.Fprintf(&buf, "%s\n%d %d\n%d\n", magic, img.Width, img.Height, maxval)
	for y := 0; y < img.Height; y++ {
		row := img.Data[y*img.Stride:]
		for i := 0; i < img.Width*img.Channels; i++ {
			j := i
			if img.Channels == 3 {
				j = i - i%3 + 2 - i%3
			}
			if sample == 2 {
				buf.WriteByte(row[2*j+1])
				buf.WriteByte(row[2*j])
			} else {
				buf.WriteByte(row[j])
			}
		}
	}
	return os.WriteFile(path, buf.Bytes(), 0o644)
}

func main() {
	output := flag.String("o", "", "write the corrected image here (PGM/PPM)")
	pMax := flag.Float64("p-max", ld.DefaultParams().PMax, "largest p of the Hough grid")
	expect := flag.Float64("expect-p", math.NaN(), "fail unless the estimated p is within -tolerance of this")
	tolerance := flag.Float64("tolerance", 0.05, "see -expect-p")
	flag.Parse()
	if flag.NArg() != 1 {
		fmt.Fprintln(os.Stderr, "usage: ldcorrect-go [-o OUTPUT] [-p-max X] [-expect-p P -tolerance T] INPUT.pgm")
		os.Exit(1)
	}
	in := flag.Arg(0)
	img, err := readPNM(in)
	if err != nil {
		fmt.Fprintln(os.Stderr, "ldcorrect-go:", err)
		os.Exit(1)
	}
	params := ld.DefaultParams()
	params.PMax = *pMax
	res, err := ld.Estimate(img, &params)
	if err != nil {
		fmt.Fprintf(os.Stderr, "ldcorrect-go: %s: %v\n", in, err)
		os.Exit(2)
	}
	summary, _ := json.Marshal(map[string]any{
		"image": in, "width": img.Width, "height": img.Height, "library": ld.Version(),
		"model": map[string]float64{"k1": res.Model.K1, "cx": res.Model.Cx, "cy": res.Model.Cy, "p": res.Model.P},
		"p0":    res.Report.P0, "error0": res.Report.Error0, "error": res.Report.Error,
		"num_lines": res.Report.NumLines, "num_points": res.Report.NumPoints,
	})
	fmt.Println(string(summary))
	if *output != "" {
		u, err := ld.NewUndistorter(res.Model, img.Width, img.Height, nil)
		if err != nil {
			fmt.Fprintln(os.Stderr, "ldcorrect-go:", err)
			os.Exit(2)
		}
		out := ld.NewImage(u.OutputWidth, u.OutputHeight, img.Channels, img.Depth)
		err = u.Apply(img, out)
		u.Close()
		if err != nil {
			fmt.Fprintln(os.Stderr, "ldcorrect-go:", err)
			os.Exit(2)
		}
		if err := writePNM(*output, out); err != nil {
			fmt.Fprintln(os.Stderr, "ldcorrect-go:", err)
			os.Exit(1)
		}
	}
	if !math.IsNaN(*expect) {
		if math.Abs(res.Model.P-*expect) > *tolerance {
			fmt.Fprintf(os.Stderr, "ldcorrect-go: p = %.4f, expected %.4f +- %.4f\n", res.Model.P, *expect, *tolerance)
			os.Exit(3)
		}
		fmt.Fprintf(os.Stderr, "ldcorrect-go: p = %.4f matches the expected %.4f +- %.4f\n", res.Model.P, *expect, *tolerance)
	}
}
